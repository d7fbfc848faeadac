#include "io/model_config.h"

#include <fmt/format.h>

#include "core/error.h"

namespace granpack::io {

Material read_material(ConfigReader& c) {
  Material m;
  m.shear_modulus = c.number("material.shear_modulus", m.shear_modulus);
  m.poisson = c.number("material.poisson", m.poisson);
  m.density = c.number("material.density", m.density);
  m.validate();
  return m;
}

ContactLaw read_contact_law(ConfigReader& c, const Material& material) {
  ContactLaw law = ContactLaw::from_material(material);
  const std::string normal = c.text("contact.normal", "hertz");
  if (normal == "power")
    law.normal.kind = NormalLaw::Kind::PowerLaw;
  else if (normal != "hertz")
    throw InputError(fmt::format("contact.normal = '{}': allowed 'hertz', 'power'", normal));
  law.normal.coefficient = c.number("contact.normal_coefficient", law.normal.coefficient);
  law.normal.exponent = c.number("contact.normal_exponent", law.normal.exponent);
  law.tangential = tangential_law_from_string(c.text("contact.tangential", "mindlin"), "contact.tangential");
  law.alpha = c.number("contact.alpha", law.alpha);
  law.friction = c.number("contact.friction", law.friction);
  law.damping.beta_n = c.number("contact.beta_n", 0.0);
  law.damping.beta_t = c.number("contact.beta_t", 0.0);
  law.damping.brilliantov_A = c.number("contact.brilliantov_A", 0.0);
  law.validate();
  return law;
}

SizeDistribution read_size_distribution(ConfigReader& c, SizeDistribution d) {
  d.kind = SizeDistribution::parse_kind(c.text("grains.distribution", SizeDistribution::kind_name(d.kind)));
  d.r1 = c.number("grains.r1", d.r1);
  d.r2 = c.number("grains.r2", d.r2);
  d.fraction_r1 = c.number("grains.fraction_r1", d.fraction_r1);
  d.lognormal_sigma = c.number("grains.lognormal_sigma", d.lognormal_sigma);
  d.validate();
  return d;
}

DynamicsSettings read_dynamics(ConfigReader& c) {
  DynamicsSettings s;
  s.time_step_factor = c.number("dynamics.time_step_factor", s.time_step_factor);
  s.skin_fraction = c.number("dynamics.skin_fraction", s.skin_fraction);
  s.damping = c.number("dynamics.damping", s.damping);
  s.rotational_damping = c.number("dynamics.rotational_damping", s.rotational_damping);
  if (!(s.time_step_factor > 0.0 && s.time_step_factor < 1.0))
    throw InputError(fmt::format("dynamics.time_step_factor = {}: must lie in (0, 1) (Appendix D)", s.time_step_factor));
  if (!(s.skin_fraction > 0.0 && s.skin_fraction <= 2.0))
    throw InputError(fmt::format("dynamics.skin_fraction = {}: must lie in (0, 2] (of R_min)", s.skin_fraction));
  if (!(s.damping >= 0.0) || !(s.rotational_damping >= 0.0))
    throw InputError("dynamics.damping and dynamics.rotational_damping must be >= 0 [1/s]");
  return s;
}

Model read_model(ConfigReader config) {
  Model m;
  m.config = std::move(config);
  try {  // range checks (Material::validate, ...) name the key; this adds the file
    m.material = read_material(m.config);
    m.law = read_contact_law(m.config, m.material);
    m.radii_3d = read_size_distribution(m.config, SizeDistribution::default_for(3));
    m.radii_2d = read_size_distribution(m.config, SizeDistribution::default_for(2));
    m.dynamics = read_dynamics(m.config);
  } catch (const InputError& e) {
    throw InputError(in_file(m.config.source_name(), e.what()));
  }
  return m;
}

ContactLaw with_overrides(ContactLaw law, const ModelOverrides& overrides) {
  if (overrides.alpha) law.alpha = *overrides.alpha;
  if (overrides.friction) law.friction = *overrides.friction;
  if (overrides.tangential) law.tangential = *overrides.tangential ? TangentialLaw::Mindlin : TangentialLaw::None;
  law.validate();
  return law;
}

}  // namespace granpack::io

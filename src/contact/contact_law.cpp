#include "contact/contact_law.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

ContactLaw ContactLaw::from_material(const Material& material) {
  material.validate();
  ContactLaw law;
  law.k_n = material.k_n();
  law.k_t = material.k_t();
  return law;
}

ContactLaw ContactLaw::frictionless(const Material& material) {
  ContactLaw law = from_material(material);
  law.tangential = TangentialLaw::None;
  law.alpha = 0.0;
  return law;
}

void ContactLaw::validate() const {
  if (!(k_n > 0.0)) throw InputError(fmt::format("contact k_n = {}: must be > 0", k_n));
  if (normal.kind == NormalLaw::Kind::PowerLaw) {
    if (!(normal.exponent >= 1.0 && normal.exponent <= 1.5))
      throw InputError(fmt::format("contact.normal_exponent = {}: must lie in [1, 1.5] (Appendix C)", normal.exponent));
    if (!(normal.coefficient > 0.0))
      throw InputError(fmt::format("contact.normal_coefficient = {}: must be > 0 [N/m^b]", normal.coefficient));
  }
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw InputError(fmt::format("contact.alpha = {}: must lie in [0, 1]", alpha));
  if (!(friction >= 0.0)) throw InputError(fmt::format("contact.friction = {}: must be >= 0", friction));
  if (!(damping.beta_n >= 0.0) || !(damping.beta_t >= 0.0) || !(damping.brilliantov_A >= 0.0))
    throw InputError("contact damping coefficients (beta_n, beta_t, brilliantov_A) must be >= 0");
}

const char* to_string(TangentialLaw law) {
  switch (law) {
    case TangentialLaw::None: return "none";
    case TangentialLaw::Mindlin: return "mindlin";
    case TangentialLaw::Microslip: return "microslip";
  }
  return "unknown";
}

TangentialLaw tangential_law_from_string(const std::string& name, const std::string& key) {
  for (TangentialLaw law : {TangentialLaw::None, TangentialLaw::Mindlin, TangentialLaw::Microslip})
    if (name == to_string(law)) return law;
  throw InputError(fmt::format("{} = '{}': allowed 'mindlin', 'microslip', 'none'", key, name));
}

std::string ContactLaw::describe() const {
  std::string normal_part = normal.kind == NormalLaw::Kind::Hertz
                                ? "Hertz (Eq. (3))"
                                : fmt::format("power law c xi^{} (Appendix C)", normal.exponent);
  std::string tangential_part =
      has_tangential() ? fmt::format("{}, alpha = {}, mu_f = {}",
                                      tangential == TangentialLaw::Microslip ? "Mindlin-Deresiewicz microslip (Appendix A)"
                                                                              : "Mindlin no-slip",
                                      alpha, friction)
                        : "none (frictionless)";
  return normal_part + "; tangential: " + tangential_part;
}

}  // namespace granpack

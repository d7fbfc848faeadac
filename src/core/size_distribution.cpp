#include "core/size_distribution.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

SizeDistribution SizeDistribution::default_for(int dim) {
  SizeDistribution d;
  if (dim == 2) {
    d.r1 = 0.7e-3 / 6.0;  // 2 R1 / 2 R2 = 1.4, (R1 + R2) / 2 = 0.1 mm
    d.r2 = 0.5e-3 / 6.0;
  }
  return d;
}

double SizeDistribution::mean_radius() const {
  switch (kind) {
    case Kind::Bidisperse: return fraction_r1 * r1 + (1.0 - fraction_r1) * r2;
    case Kind::Monodisperse: return r1;
    case Kind::Uniform: return 0.5 * (r1 + r2);
    case Kind::Lognormal: return r1 * std::exp(0.5 * lognormal_sigma * lognormal_sigma);
  }
  return r1;
}

SizeDistribution::Kind SizeDistribution::parse_kind(const std::string& name) {
  if (name == "bidisperse") return Kind::Bidisperse;
  if (name == "monodisperse") return Kind::Monodisperse;
  if (name == "uniform") return Kind::Uniform;
  if (name == "lognormal") return Kind::Lognormal;
  throw InputError(fmt::format("grains.distribution = \"{}\": allowed are bidisperse, monodisperse, uniform, lognormal", name));
}

std::string SizeDistribution::kind_name(Kind kind) {
  switch (kind) {
    case Kind::Bidisperse: return "bidisperse";
    case Kind::Monodisperse: return "monodisperse";
    case Kind::Uniform: return "uniform";
    case Kind::Lognormal: return "lognormal";
  }
  return "?";
}

void SizeDistribution::validate() const {
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(fmt::format("grains.{} = {}: must be a radius > 0 [m]", key, v));
  };
  positive("r1", r1);
  if (kind == Kind::Bidisperse || kind == Kind::Uniform) positive("r2", r2);
  if (kind == Kind::Bidisperse && !(fraction_r1 >= 0.0 && fraction_r1 <= 1.0))
    throw InputError(fmt::format("grains.fraction_r1 = {}: must lie in [0, 1]", fraction_r1));
  if (kind == Kind::Uniform && !(r2 >= r1)) throw InputError(fmt::format("grains.r2 = {}: must be >= r1 = {} for a uniform distribution", r2, r1));
  if (kind == Kind::Lognormal && !(lognormal_sigma >= 0.0 && lognormal_sigma < 1.0))
    throw InputError(fmt::format("grains.lognormal_sigma = {}: must lie in [0, 1)", lognormal_sigma));
}

std::vector<double> SizeDistribution::sample(std::size_t n, Random& rng) const {
  validate();
  std::vector<double> radii(n);
  switch (kind) {
    case Kind::Bidisperse: {
      const auto n1 = static_cast<std::size_t>(std::llround(fraction_r1 * static_cast<double>(n)));
      for (std::size_t i = 0; i < n; ++i) radii[i] = i < n1 ? r1 : r2;
      break;
    }
    case Kind::Monodisperse:
      for (auto& r : radii) r = r1;
      break;
    case Kind::Uniform:
      for (auto& r : radii) r = rng.uniform(r1, r2);
      break;
    case Kind::Lognormal:
      // Truncated at 3 sigma so that the neighbour cut-off stays bounded.
      for (auto& r : radii) {
        double g = rng.normal();
        while (std::abs(g) > 3.0) g = rng.normal();
        r = r1 * std::exp(lognormal_sigma * g);
      }
      break;
  }
  return radii;
}

}  // namespace granpack

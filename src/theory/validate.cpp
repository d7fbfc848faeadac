#include "theory/validate.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"

namespace granpack::theory {

namespace {

[[noreturn]] void fail(std::string_view name, double value, std::string_view rule, std::string_view what) {
  if (what.empty()) throw InputError(fmt::format("{} = {}: must be {}", name, value, rule));
  throw InputError(fmt::format("{} = {}: must be {} [{}]", name, value, rule, what));
}

}  // namespace

void require_positive(std::string_view name, double value, std::string_view what) {
  if (!(std::isfinite(value) && value > 0.0)) fail(name, value, "a finite number > 0", what);
}

void require_non_negative(std::string_view name, double value, std::string_view what) {
  if (!(std::isfinite(value) && value >= 0.0)) fail(name, value, "a finite number >= 0", what);
}

void require_negative(std::string_view name, double value, std::string_view what) {
  if (!(std::isfinite(value) && value < 0.0)) fail(name, value, "a finite number < 0", what);
}

void require_open_interval(std::string_view name, double value, double lo, double hi, std::string_view what) {
  if (!(value > lo && value < hi)) fail(name, value, fmt::format("in ({}, {})", lo, hi), what);
}

void require_material(const Material& material) {
  require_positive("mu_g", material.shear_modulus, "grain shear modulus, Pa");
  require_open_interval("nu_g", material.poisson, -1.0, 0.5, "grain Poisson ratio");
  require_positive("rho_g", material.density, "grain density, kg/m^3");
}

}  // namespace granpack::theory

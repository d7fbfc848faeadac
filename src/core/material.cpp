#include "core/material.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

void Material::validate() const {
  if (!(shear_modulus > 0.0) || !std::isfinite(shear_modulus))
    throw InputError(fmt::format("material.shear_modulus = {}: must be a finite number > 0 [Pa]", shear_modulus));
  if (!(poisson > -1.0 && poisson < 0.5))
    throw InputError(fmt::format("material.poisson = {}: must lie in (-1, 0.5)", poisson));
  if (!(density > 0.0) || !std::isfinite(density))
    throw InputError(fmt::format("material.density = {}: must be a finite number > 0 [kg/m^3]", density));
}

}  // namespace granpack

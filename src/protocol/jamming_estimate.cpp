#include "protocol/jamming_estimate.h"

#include <cmath>
#include <numbers>

#include "contact/pair_kernel.h"

namespace granpack {

double jammed_pressure(const ContactLaw& law, double R, double xi, int dim) {
  const double F = normal_elastic(law, xi, std::sqrt(R * xi)).force;
  return dim == 3 ? 6.0 * 0.64 * F / (4.0 * std::numbers::pi * R * R) : 4.0 * 0.84 * F / (2.0 * std::numbers::pi * R);
}

double jammed_mean_overlap(const ContactLaw& law, double R, double p, int dim) {
  const double b = law.normal.kind == NormalLaw::Kind::Hertz ? 1.5 : law.normal.exponent;
  return R * std::pow(p / jammed_pressure(law, R, R, dim), 1.0 / b);
}

}  // namespace granpack

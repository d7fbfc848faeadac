#include "theory/isotropic.h"

namespace granpack::theory {

double poisson_ratio_3d(double bulk, double shear) { return (3.0 * bulk - 2.0 * shear) / (2.0 * (3.0 * bulk + shear)); }

double poisson_ratio_3d_as_printed(double bulk, double shear) {
  return (bulk - 2.0 * shear / 3.0) / (2.0 * (bulk - shear / 3.0));
}

double poisson_ratio_2d(double bulk, double shear) { return (bulk - shear) / (bulk + shear); }

}  // namespace granpack::theory

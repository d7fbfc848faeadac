#include "measure/fabric.h"

#include <cmath>
#include <limits>

namespace granpack {

Fabric fabric_tensor(const std::vector<ContactRecord>& contacts, int dim) {
  Fabric f;
  if (contacts.empty()) {
    f.anisotropy = f.isotropic_within = std::numeric_limits<double>::quiet_NaN();
    return f;
  }
  for (const auto& c : contacts) f.tensor += c.normal * c.normal.transpose();
  f.tensor /= static_cast<double>(contacts.size());
  const auto D = static_cast<Eigen::Index>(dim);
  const Eigen::MatrixXd block = f.tensor.topLeftCorner(D, D);
  const double trace = block.trace();
  const Eigen::MatrixXd deviator = block - (trace / static_cast<double>(dim)) * Eigen::MatrixXd::Identity(D, D);
  f.anisotropy = deviator.norm() / trace;
  f.isotropic_within = 3.0 * std::sqrt((1.0 - 1.0 / dim) / static_cast<double>(contacts.size()));
  return f;
}

}  // namespace granpack

#include "measure/force_distribution.h"

#include <cmath>

namespace granpack {

ForceDistribution normal_force_distribution(const std::vector<ContactRecord>& contacts, double bin_width, double max_ratio) {
  ForceDistribution d;
  d.bin_width = bin_width;
  d.density.assign(static_cast<std::size_t>(std::ceil(max_ratio / bin_width)), 0.0);
  if (contacts.empty()) return d;
  for (const auto& c : contacts) d.mean_force += c.normal_force;
  d.mean_force /= static_cast<double>(contacts.size());
  if (!(d.mean_force > 0.0)) return d;
  const double weight = 1.0 / (static_cast<double>(contacts.size()) * bin_width);
  for (const auto& c : contacts) {
    const auto k = static_cast<std::size_t>(c.normal_force / d.mean_force / bin_width);
    if (k < d.density.size())
      d.density[k] += weight;
    else
      ++d.overflow;
  }
  return d;
}

}  // namespace granpack

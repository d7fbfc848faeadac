// Distribution of the normal contact forces P(f / <f>) (docs/analysis.md), as a
// normalised histogram: density[k] for f/<f> in [k w, (k + 1) w); forces
// beyond the last bin are counted in `overflow`.
#pragma once

#include <vector>

#include "measure/contacts.h"

namespace granpack {

struct ForceDistribution {
  double bin_width = 0.25;
  double mean_force = 0.0;       // <f> [N]
  std::vector<double> density;   // integrates to 1 - overflow fraction
  std::size_t overflow = 0;
};

ForceDistribution normal_force_distribution(const std::vector<ContactRecord>& contacts, double bin_width = 0.25,
                                            double max_ratio = 5.0);

}  // namespace granpack

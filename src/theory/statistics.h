// Statistics over seeds: the mean and the standard error of the mean, for
// every table granpack writes (sweep.json, the reproduction's seed tables);
// the figures read them, they do not recompute them.
#pragma once

#include <cstddef>
#include <vector>

namespace granpack::theory {

// Mean and standard error of the mean, s / sqrt(n) with the sample
// standard deviation s (n - 1 in the denominator). n = 0: both NaN; n = 1:
// the value and NaN (no scatter to estimate it from).
struct MeanSE {
  double mean = 0.0, standard_error = 0.0;
  std::size_t n = 0;
};
MeanSE mean_and_standard_error(const std::vector<double>& values);

}  // namespace granpack::theory

#include "theory/statistics.h"

#include <cmath>
#include <limits>

namespace granpack::theory {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

MeanSE mean_and_standard_error(const std::vector<double>& values) {
  MeanSE s;
  s.n = values.size();
  if (s.n == 0) return {nan, nan, 0};
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n == 1) {
    s.standard_error = nan;
    return s;
  }
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  const double n = static_cast<double>(s.n);
  s.standard_error = std::sqrt(squares / (n - 1.0) / n);
  return s;
}

}  // namespace granpack::theory

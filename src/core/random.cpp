#include "core/random.h"

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/types.h"

namespace granpack {

double Random::normal() {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

std::string Random::serialize() const {
  std::ostringstream out;
  out << engine_;
  return out.str();
}

void Random::deserialize(const std::string& text) {
  std::istringstream in(text);
  std::mt19937_64 e;
  in >> e;
  if (in.fail()) throw InputError("random-number state is malformed");
  engine_ = e;
}

}  // namespace granpack

#include "theory/synthetic_contacts.h"

#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "theory/emt.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

Vec3 random_unit(Random& rng, int dim) {
  if (dim == 2) {
    const double t = rng.uniform(0.0, 2.0 * kPi);
    return {std::cos(t), std::sin(t), 0.0};
  }
  const double cos_t = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * kPi);
  const double sin_t = std::sqrt(1.0 - cos_t * cos_t);
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}

// Uniform random rotation from a random unit quaternion (normal deviates);
// in 2D a uniform rotation about z.
Mat3 random_rotation(Random& rng, int dim) {
  if (dim == 2) return Eigen::AngleAxisd(rng.uniform(0.0, 2.0 * kPi), Vec3::UnitZ()).toRotationMatrix();
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

// z points spread evenly: a Fibonacci set on the sphere, equal angles on the circle.
std::vector<Vec3> spread_directions(int z, int dim) {
  std::vector<Vec3> out;
  if (dim == 2) {
    for (int k = 0; k < z; ++k) out.emplace_back(std::cos(2.0 * kPi * k / z), std::sin(2.0 * kPi * k / z), 0.0);
    return out;
  }
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < z; ++k) {
    const double cos_t = 1.0 - (2.0 * k + 1.0) / z;
    const double sin_t = std::sqrt(1.0 - cos_t * cos_t);
    out.emplace_back(sin_t * std::cos(golden * k), sin_t * std::sin(golden * k), cos_t);
  }
  return out;
}

}  // namespace

SyntheticPacking synthetic_packing(const Material& material, std::size_t n_grains, int z, double radius,
                                   double pressure, double phi, ContactDirections directions, std::uint64_t seed,
                                   int dim) {
  if (n_grains == 0) throw InputError("grains = 0: must be >= 1");
  if (z < 1) throw InputError("Z = " + std::to_string(z) + ": contacts per synthetic grain must be >= 1");
  require_positive("p", pressure, "confining pressure");
  require_positive("radius", radius, "m");
  SyntheticPacking out;
  out.xi = radius * emt(material, {pressure, phi, static_cast<double>(z), 0.0}, {dim, radius}).strain;
  const double grain_volume = dim == 3 ? (4.0 / 3.0) * kPi * radius * radius * radius : kPi * radius * radius;
  out.volume = static_cast<double>(n_grains) * grain_volume / phi;
  const double root = std::sqrt(radius * out.xi);
  const std::vector<Vec3> spread = spread_directions(z, dim);
  Random rng(seed);
  out.grains.resize(n_grains);
  for (auto& grain : out.grains) {
    const Mat3 rot = directions == ContactDirections::Spread ? random_rotation(rng, dim) : Mat3::Identity();
    for (int k = 0; k < z; ++k) {
      const Vec3 n = directions == ContactDirections::Spread ? Vec3(rot * spread[k]) : random_unit(rng, dim);
      grain.push_back({2.0 * radius * n, radius, 0.5 * material.k_n() * root, 0.5 * material.k_t() * root});
    }
  }
  return out;
}

}  // namespace granpack::theory

#include "theory/synthetic_contacts.h"

#include <cmath>

#include "core/error.h"
#include "core/random.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

Vec3 random_unit(Random& rng) {
  const double cos_t = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2.0 * kPi);
  const double sin_t = std::sqrt(1.0 - cos_t * cos_t);
  return {sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t};
}

// Uniform random rotation from a random unit quaternion (normal deviates).
Mat3 random_rotation(Random& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  q.normalize();
  return q.toRotationMatrix();
}

std::vector<Vec3> fibonacci_sphere(int z) {
  std::vector<Vec3> out;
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
                                   double pressure, double phi, ContactDirections directions, std::uint64_t seed) {
  if (n_grains == 0) throw InputError("grains = 0: must be >= 1");
  if (z < 1) throw InputError("Z = " + std::to_string(z) + ": contacts per synthetic grain must be >= 1");
  SyntheticPacking out;
  out.xi = emt_overlap(material, pressure, phi, static_cast<double>(z), radius);
  out.volume = static_cast<double>(n_grains) * (4.0 / 3.0) * kPi * radius * radius * radius / phi;
  const double root = std::sqrt(radius * out.xi);
  const std::vector<Vec3> spread = fibonacci_sphere(z);
  Random rng(seed);
  out.grains.resize(n_grains);
  for (auto& grain : out.grains) {
    const Mat3 rot = directions == ContactDirections::Spread ? random_rotation(rng) : Mat3::Identity();
    for (int k = 0; k < z; ++k) {
      const Vec3 n = directions == ContactDirections::Spread ? Vec3(rot * spread[k]) : random_unit(rng);
      grain.push_back({2.0 * radius * n, radius, 0.5 * material.k_n() * root, 0.5 * material.k_t() * root});
    }
  }
  return out;
}

}  // namespace granpack::theory

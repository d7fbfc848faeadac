#include "core/particles.h"

#include <algorithm>
#include <numeric>

namespace granpack {

void Particles::resize(std::size_t n) {
  id.resize(n);
  radius.resize(n);
  mass.resize(n);
  inertia.resize(n);
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  omega.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  torque.resize(n, Vec3::Zero());
}

void Particles::assign_mass(const Material& material) {
  for (std::size_t i = 0; i < size(); ++i) {
    const double R = radius[i];
    mass[i] = material.density * 4.0 / 3.0 * kPi * R * R * R;
    inertia[i] = 0.4 * mass[i] * R * R;
  }
}

double Particles::grain_volume(double R, int dim) { return dim == 3 ? 4.0 / 3.0 * kPi * R * R * R : kPi * R * R; }

double Particles::solid_volume(int dim) const {
  double v = 0.0;
  for (double R : radius) v += grain_volume(R, dim);
  return v;
}

double Particles::min_radius() const { return radius.empty() ? 0.0 : *std::min_element(radius.begin(), radius.end()); }
double Particles::mean_radius() const {
  return radius.empty() ? 0.0 : std::accumulate(radius.begin(), radius.end(), 0.0) / static_cast<double>(radius.size());
}
double Particles::max_radius() const { return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end()); }

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
}  // namespace

void Particles::permute(const std::vector<std::size_t>& order) {
  apply_order(id, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inertia, order);
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(omega, order);
  apply_order(force, order);
  apply_order(torque, order);
}

}  // namespace granpack

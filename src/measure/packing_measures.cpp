#include "measure/packing_measures.h"

#include <algorithm>
#include <cmath>

#include "measure/packing_fraction.h"

namespace granpack {

PackingMeasures measure_packing(const System& system, const std::vector<ContactRecord>& contacts) {
  PackingMeasures m;
  const auto& R = system.particles().radius;
  double sum_force = 0.0;
  for (const auto& c : contacts) {
    m.stress += symmetric_outer(c.branch, c.force_on_j);
    sum_force += c.force_on_j.norm();
    m.max_overlap_ratio = std::max(m.max_overlap_ratio, c.overlap / std::min(R[c.i], R[c.j]));
    if (c.sliding) ++m.sliding_contacts;
  }
  m.stress /= system.cell().volume();
  m.pressure = m.stress.trace() / system.dim();
  m.packing_fraction = packing_fraction(system);
  m.coordination = coordination(system.size(), system.dim(), system.law().has_tangential(), contacts);
  double load_bearing = 0.0;
  for (std::size_t g = 0; g < system.size(); ++g)
    if (!m.coordination.is_rattler[g]) load_bearing += Particles::grain_volume(R[g], system.dim());
  m.packing_fraction_nonrattler = load_bearing / system.cell().volume();
  if (contacts.empty()) {
    m.unbalanced_force_ratio = m.torque_ratio = INFINITY;
    return m;
  }
  m.mean_contact_force = sum_force / static_cast<double>(contacts.size());
  const auto& f = system.particles().force;
  const auto& T = system.particles().torque;
  double unbalanced = 0.0, torque = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    unbalanced += f[i].norm();
    torque += T[i].norm() / R[i];
  }
  const double n = static_cast<double>(f.size());
  m.unbalanced_force_ratio = unbalanced / n / m.mean_contact_force;
  m.torque_ratio = torque / n / m.mean_contact_force;
  return m;
}

}  // namespace granpack

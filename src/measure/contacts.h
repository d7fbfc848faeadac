// The contacts of a configuration as a plain list, evaluated statically from
// the System's current state (diagnostics never change the history:
// the tangential forces are read from a copy). Everything the measurements,
// the force-chain analysis and the linear response need about one contact.
#pragma once

#include <vector>

#include "dynamics/system.h"

namespace granpack {

struct ContactRecord {
  std::uint32_t i, j;     // grain indices, i < j
  Vec3 branch;            // d = x_j - x_i (minimum image) [m]
  Vec3 normal;            // n = d / |d|
  double overlap;         // half overlap xi [m]
  double normal_force;    // F_n >= 0 [N] (elastic)
  Vec3 tangential_force;  // F_t on grain i [N]
  Vec3 force_on_j;        // f_j = F_n n - F_t [N]
  double normal_stiffness;      // dF_n/dxi [N/m]
  double tangential_stiffness;  // alpha k_t (R xi)^(1/2) / 2 [N/m]
  bool sliding;
};

std::vector<ContactRecord> contact_records(const System& system);

// A contact is mobilised, at its Coulomb limit, when |F_t| >= (1 - tolerance)
// mu_f F_n: the stored force is capped there, so the tolerance only absorbs
// round-off.
inline constexpr double kMobilisedTolerance = 1e-6;
inline bool is_mobilised(const ContactRecord& record, double friction, double tolerance = kMobilisedTolerance) {
  return record.normal_force > 0.0 && record.tangential_force.norm() >= (1.0 - tolerance) * friction * record.normal_force;
}
// The mobilised contacts of the system at its law's mu_f (0 without tangential forces).
std::size_t mobilised_contacts(const System& system);

// Whether the packing's stored tangential forces are part of its state:
// its law has a tangential part and some contact carries F_t != 0.
bool held_by_friction(const System& packing);

}  // namespace granpack

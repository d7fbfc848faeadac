// The static measurements of a configuration (docs/conventions.md
// "Measurements") in one place:
// Love–Weber stress (Eq. (27), compressive positive) from the contact
// list, p = tr(sigma)/D, phi, Z with and without rattlers, the unbalanced-
// force ratio and the contact-force statistics. It reads the System and
// never changes it: the stress is summed from contact_records (a copy of
// the history), the grain forces are those of the last evaluation.
#pragma once

#include "measure/contacts.h"
#include "measure/coordination.h"

namespace granpack {

struct PackingMeasures {
  Mat3 stress = Mat3::Zero();  // [Pa] (2D: [N/m])
  double pressure = 0.0;
  double packing_fraction = 0.0;
  // phi_nr: the solid fraction of the non-rattler grains; with Z_nonrattler
  // the density of load-bearing contacts the theories use (docs/theory.md
  // "Contact density").
  double packing_fraction_nonrattler = 0.0;
  Coordination coordination;
  // mean |F_i| over all grains (rattlers included) / mean contact force;
  // infinite without contacts (measure/equilibrium.h).
  double unbalanced_force_ratio = 0.0;
  // mean |T_i| / R_i over all grains / mean contact force (0 without tangential forces).
  double torque_ratio = 0.0;
  double mean_contact_force = 0.0;  // mean |f| over contacts [N]
  double max_overlap_ratio = 0.0;   // max xi / min(R_i, R_j)
  std::size_t sliding_contacts = 0;
};

PackingMeasures measure_packing(const System& system, const std::vector<ContactRecord>& contacts);
inline PackingMeasures measure_packing(const System& system) { return measure_packing(system, contact_records(system)); }

}  // namespace granpack

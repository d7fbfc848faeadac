// The one verdict on mechanical equilibrium that every command gives
// (docs/preparation.md "Equilibrium"). A packing is at equilibrium only when
// all of these hold:
//   pressure      |p - p_t| / p_t <= tolerance        (when a target p_t is given)
//   force_ratio   mean |F_i| over ALL grains / mean contact force <= tolerance
//   torque_ratio  mean |T_i| / R_i over all grains / mean contact force <= tolerance
//                 (when tangential forces act)
//   backbone      the non-rattler fraction >= a floor (default 0.5), and
//   Z_nonrattler  >= Z_iso - 2D / N_nr, Z_iso = 2D (frictionless) or D + 1
//                 (frictional): the isostatic count of a periodic rigid
//                 network, less an O(1/N) margin for its D global translations.
// Rattlers count in the force and torque sums: a grain left with a net force
// is not at rest, whether or not it carries load. A state with no contacts,
// or whose grains are all rattlers, has no backbone and is never balanced.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "measure/packing_measures.h"

namespace granpack {

struct EquilibriumTolerances {
  double pressure = 1e-3;            // on |p - p_t| / p_t
  double force = 1e-5;               // on the force ratio
  double torque = 1e-5;              // on the torque ratio
  double min_backbone_fraction = 0.5;  // non-rattler fraction floor
  void validate() const;             // InputError naming the bad tolerance
};

struct EquilibriumCriterion {
  std::string name;   // pressure, force_ratio, torque_ratio, backbone_fraction, Z_nonrattler
  double value = 0.0;
  double limit = 0.0;
  bool at_most = true;  // value <= limit (else value >= limit)
  bool ok = false;
};

struct EquilibriumVerdict {
  bool at_equilibrium = false;
  bool has_backbone = false;  // backbone_fraction and Z_nonrattler both hold
  std::vector<EquilibriumCriterion> criteria;
  std::vector<std::string> reasons;  // one sentence per failed criterion
  const EquilibriumCriterion* find(std::string_view name) const;
  std::string summary() const;  // "equilibrium" or the reasons joined
};

// target_pressure: p_t [Pa] (2D: N/m), or none (no pressure criterion).
// target_axis >= 0: p_t is the target of sigma_aa on that axis instead
// (a uniaxial cell; criterion "axial_stress", with the pressure tolerance).
EquilibriumVerdict equilibrium_verdict(const System& system, const PackingMeasures& m, std::optional<double> target_pressure,
                                       const EquilibriumTolerances& tolerances, int target_axis = -1);

}  // namespace granpack

// Uniaxial compression (for Fig. 11a: a frictional packing under
// uniaxial compression near phi_c): the cell is strained along one axis
// only, de = -eps e_a e_a (the other cell vectors keep their lengths), in
// increments, each applied at a constant strain rate and then relaxed at
// fixed cell with the damped dynamics (tangential forces and friction as
// the law has them), as the isotropic preparation does (preparation.h): a
// continuous servo would stop on the rate-dependent collisional stress of
// the gas long before jamming. An increment whose relaxed axial stress
// overshoots the target by more than overshoot_factor is undone and
// retried four times smaller, so the first relaxed state with
// sigma_aa >= sigma_t lies within [sigma_t, overshoot_factor sigma_t]; it is
// then relaxed to force_tolerance (if it unjams there, as frictional
// packings just above jamming can, the compression resumes). A low target (1e3 - 1e4 Pa) leaves the
// packing just above jamming: near phi_c. The lateral stresses are whatever
// the packing carries: the anisotropy of stress and fabric is the point.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "dynamics/integrator.h"

namespace granpack {

struct UniaxialSettings {
  int axis = 2;                       // compressed axis (2D: 0 or 1)
  double target_stress = 1e4;         // sigma_t on the axis [Pa] (2D: [N/m]), compressive positive
  double strain_per_step = 1e-5;      // rate of the increments
  double initial_increment = 5e-3;    // first increment (linear strain)
  double overshoot_factor = 3.0;
  double time_step = 0.0;             // dt [s]
  GlobalDamping damping;
  double stage_force_tolerance = 1e-2;   // relaxation after each increment, or until the stress settles...
  double settle_tolerance = 1e-2;        // ...within this fraction over four damping times
  double force_tolerance = 1e-4;      // final unbalanced-force ratio (rattlers excluded)
  std::uint64_t max_steps = 5000000;  // budget over all stages
};

struct UniaxialResult {
  bool converged = false;             // reached sigma_t and then force balance
  std::uint64_t steps = 0;
  std::uint64_t increments = 0, rejected_increments = 0;
  double axial_strain = 0.0;          // accepted increments, compression positive
  Mat3 stress = Mat3::Zero();         // final, compressive positive
  double unbalanced_force_ratio = 0.0;
  std::uint64_t unjammed = 0;         // final relaxations that unjammed (compression resumed)
  std::string diagnosis;              // why it did not converge
};

// Called after each relaxed increment (steps so far, relaxed axial stress, accepted).
using UniaxialObserver = std::function<void(std::uint64_t, double, bool)>;

UniaxialResult compress_uniaxially(System& system, const UniaxialSettings& settings, const UniaxialObserver& observer = {});

}  // namespace granpack

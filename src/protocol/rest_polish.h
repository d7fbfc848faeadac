// Before a linear response (response/linear_response.h), which answers for
// a packing at rest: a frictionless packing whose force ratio is above the
// tolerance is brought to rest at fixed cell by the preparation's Newton
// polish (protocol/newton_polish.h, CellFreedom::Fixed), with FIRE at fixed
// cell wherever Newton fails. The cell is held, so the pressure moves; the
// result says by how much, and what the residual was before and after.
// A residue matters more than its size suggests: a force ratio that the
// equilibrium verdict accepts visibly moves mu(alpha = 0)
// (docs/preparation.md "Polish before the linear response";
// bench/results/2026-12-25-choices-in-the-code.md, "A residue before the linear response").
// A packing whose law has tangential forces is left as it is (`applies`
// false): its moduli start from fresh springs, whose normal-force balance
// the caller judges (workflow/packing_gates.h).
#pragma once

#include <cstdint>
#include <string>

#include "dynamics/system.h"

namespace granpack {

struct RestPolishSettings {
  double force_tolerance = 1e-10;       // on the force ratio (all grains); the round-off floor where above it
  double first_fire_tolerance = 1e-6;   // FIRE's first target where Newton fails (then 100x smaller, ...)
  double time_step = 0.0;               // FIRE's starting step [s]
  std::uint64_t max_fire_iterations = 200000;  // per FIRE attempt
};

struct RestPolish {
  bool applies = false;   // frictionless, with contacts, and above the tolerance
  bool converged = true;  // at rest after the polish (true where it did not apply)
  std::string diagnosis;  // why not
  double force_ratio_before = 0.0, force_ratio_after = 0.0;
  double pressure_before = 0.0, pressure_after = 0.0;  // [Pa] (2D: N/m)
  double round_off_floor = 0.0;                        // where the polish stopped at it
  int newton_iterations = 0;
  std::uint64_t fire_iterations = 0;
  double seconds = 0.0;
};

// The state as it is (forces primed): force ratio, p, and whether a polish
// applies; nothing polished.
RestPolish rest_as_given(const System& system, const RestPolishSettings& settings);
// Polishes `system` in place (its forces primed on return).
RestPolish polish_to_rest(System& system, const RestPolishSettings& settings);

}  // namespace granpack

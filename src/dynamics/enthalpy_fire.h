// Jamming at a fixed pressure by minimising the enthalpy H = U + p_t V over
// the grain positions (and spins, where tangential forces act) and the cell
// (docs/preparation.md "Default: enthalpy minimisation"). The minimiser is FIRE 2.0
// (Guénolé, Nöhring, Vaid, Houllé, Xie, Prakash & Bitzek, Comput. Mater.
// Sci. 175, 109584, 2020: semi-implicit Euler, a delay of N_delay steps
// before dt grows, a half step back and a velocity reset when the power
// P = F.v turns negative, dt bounded below), with the cell strain as extra
// degrees of freedom, the way LAMMPS's fix box/relax and jax-md's NPT
// minimisations treat the box.
//
// The cell coordinate: a symmetric strain rate W (x -> (I + W dt) x and
// H -> (I + W dt) H each step); its generalised force is
//   G = -dH/de = V (sigma - p_t I)          (sigma compressive positive)
// projected on the strains the cell may take (isotropic: tr(G)/D I_D;
// relaxed: every component, so that the shear stresses relax to zero;
// uniaxial: G_aa of the last axis a).
// The cell has a power test of its own (G.W < 0 stops the cell alone) and
// its own mixing; the grains' power decides dt, alpha and their reset.
// So that one FIRE step means the same for grains and cell, the strain is
// measured in units of the mean grain diameter d (coordinate d e) and
// carries the mass N <m>: its affine stiffness sum_c k_c r_c^2 / d^2 ~ N_c k
// then oscillates at the frequency of a contact, about (Z/2)^(1/2) (k/m)^(1/2).
// Spins enter as R theta (force T / R, mass I / R^2), as in the stiffness
// matrix (response/stiffness.h). With tangential springs the half step back
// is skipped: the springs have integrated the step and cannot be unwound.
// The cell's strain rate is capped (the compression rate, a parameter: it
// changes Z of frictional packings); dt is capped by the stiffest contact
// (dynamics/time_step.h; see max_step_times_frequency).
#pragma once

#include <cstdint>
#include <string>

#include "dynamics/system.h"
#include "dynamics/time_step.h"

namespace granpack {

// Which strains the cell may take while the enthalpy is minimised.
enum class CellFreedom {
  Fixed,      // the cell is held (energy minimisation at fixed volume)
  Isotropic,  // uniform scaling: the shape is kept, p -> p_t
  Relaxed,    // every strain component: sigma -> p_t I (no shear stress)
  Uniaxial,   // the last axis only (the others keep their lengths): sigma_aa -> p_t on it (Fig. 11a)
};
const char* to_string(CellFreedom c);
// The inverse of to_string; throws InputError naming an unknown name.
CellFreedom cell_freedom_from(const std::string& name);

struct EnthalpyFireSettings {
  double target_pressure = 0.0;  // p_t [Pa] (2D: [N/m])
  CellFreedom cell = CellFreedom::Isotropic;
  double time_step = 0.0;        // dt_MD [s]: the starting step and the unit of dt_max, dt_min
  double max_strain_rate = 0.0;  // cap on |W_ab| [1/s] (0: none)
  // FIRE 2.0 (the paper's Table 1 and LAMMPS min_style fire defaults).
  int delay = 20;
  double f_inc = 1.1, f_dec = 0.5, alpha_start = 0.25, f_alpha = 0.99;
  double dt_max_factor = 100.0;  // dt_max / dt_MD; the stiffest-contact cap usually binds first
  double dt_min_factor = 0.02;   // dt_min / dt_MD
  // The cap dt omega <= this, omega the stiffest contact's frequency
  // (dynamics/time_step.h). FIRE needs a stable step, not an accurate one:
  // semi-implicit Euler is stable while dt omega_max < 2, and the network's
  // omega_max lies above the stiffest pair's, so the edge comes earlier in
  // these units. 0.6 keeps a factor 2 from it; a smaller cap costs
  // iterations, a larger one saves few
  // (bench/results/2026-12-25-choices-in-the-code.md, "FIRE's step cap").
  double max_step_times_frequency = 0.6;
  // The same cap where spins move (tangential forces act): the MD bound
  // (dynamics/time_step.h). The spins' tangential springs oscillate faster
  // than the normal ones that omega measures, and with the frictionless cap
  // a frictional preparation no longer converged
  // (bench/results/2026-12-25-choices-in-the-code.md, "FIRE's step cap with spins").
  double max_step_times_frequency_spins = kMaxStepTimesFrequency;
  void validate() const;
};

// Everything an iteration needs beyond the System (checkpointed as is).
struct EnthalpyFireState {
  double dt = 0.0;
  double last_dt = 0.0;  // the step of the last drift (for the half step back)
  double alpha = 0.0;
  std::uint64_t iteration = 0, last_negative = 0, negatives_in_row = 0;
  Mat3 cell_velocity = Mat3::Zero();  // W [1/s]
  static EnthalpyFireState start(const EnthalpyFireSettings& s);
};

// -dH/de of the current stress, projected on the cell's freedom [J].
Mat3 enthalpy_cell_force(const Mat3& stress, double volume, double target_pressure, CellFreedom cell, int dim);

// One FIRE 2.0 iteration from the forces `f` of the current configuration;
// returns those of the new one.
ForceSummary enthalpy_fire_step(System& system, const EnthalpyFireSettings& settings, EnthalpyFireState& state,
                                const ForceSummary& f);

}  // namespace granpack

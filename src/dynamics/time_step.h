// Time step (Appendix D): dt = a R_min (rho_g / mu_g)^(1/2), a < 1, the time
// for a shear wave to cross a grain. Because Hertz contacts stiffen with
// overlap, the step is also checked against the stiffest contact present:
// with omega^2 = k (1/m_i + 1/m_j) and k = (1/2) dF_n/dxi, velocity Verlet
// resolves a contact oscillation when dt omega is small; we require
// dt omega <= 0.3 (at least ~20 steps per period) and report the safe dt.
#pragma once

#include <string>

#include "core/material.h"
#include "dynamics/system.h"

namespace granpack {

double paper_time_step(double a, double min_radius, const Material& material);

struct TimeStepCheck {
  bool ok = true;
  double dt = 0.0, limit = 0.0;
  double dt_omega = 0.0;  // dt times the fastest contact frequency
  double safe_dt = 0.0;   // largest dt that passes the check (inf without contacts)
  // In words (built on demand: FIRE checks every step).
  std::string message() const;
};

inline constexpr double kMaxStepTimesFrequency = 0.3;

// `limit`: the bound on dt omega (a minimiser, which needs stability but
// not accuracy, may allow more: dynamics/enthalpy_fire.h).
TimeStepCheck check_time_step(double dt, const ForceSummary& forces, double limit = kMaxStepTimesFrequency);

}  // namespace granpack

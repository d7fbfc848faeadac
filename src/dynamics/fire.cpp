#include "dynamics/fire.h"

#include <cmath>

#include "dynamics/integrator.h"
#include "dynamics/time_step.h"

namespace granpack {

FireState::FireState(double dt_start, const FireParameters& p)
    : parameters(p), dt(dt_start), dt_max(p.dt_max_factor * dt_start), alpha(p.alpha_start) {}

ForceSummary fire_step(System& system, FireState& s) {
  const ForceSummary f = velocity_verlet_step(system, s.dt, Mat3::Zero(), GlobalDamping{});
  Particles& p = system.particles();
  double power = 0.0, v2 = 0.0, f2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    power += p.force[i].dot(p.velocity[i]);
    v2 += p.velocity[i].squaredNorm();
    f2 += p.force[i].squaredNorm();
  }
  const FireParameters& c = s.parameters;
  if (power > 0.0) {
    const double scale = f2 > 0.0 ? s.alpha * std::sqrt(v2 / f2) : 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] = (1.0 - s.alpha) * p.velocity[i] + scale * p.force[i];
    if (++s.positive_steps > c.n_min) {
      s.dt = std::min(s.dt * c.f_inc, s.dt_max);
      s.alpha *= c.f_alpha;
    }
  } else {
    for (auto& v : p.velocity) v.setZero();
    for (auto& w : p.omega) w.setZero();
    s.dt *= c.f_dec;
    s.alpha = c.alpha_start;
    s.positive_steps = 0;
  }
  // Never let the growing step outrun the stiffest contact (time_step.h).
  const TimeStepCheck check = check_time_step(s.dt, f);
  if (!check.ok) s.dt = check.safe_dt;
  return f;
}

}  // namespace granpack

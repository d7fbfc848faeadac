// Appendix A: the Mindlin–Deresiewicz tangential law with microslip, in the
// incremental form of Thornton & Randall (1988) and Thornton & Yin (1991):
//   dF_t = eps k ds  +/- mu_f (1 - eps) dF_n,     k = alpha k_t (R xi)^(1/2),
// eps = 1 when no microslip occurs (|k ds| < mu_f dF_n), otherwise
// eps = theta = (1 - X)^(1/3) with X by stage of the loading path:
//   loading   X = (T + mu_f dN) / (mu_f N)                 sign +
//   unloading X = (T* - T + 2 mu_f dN) / (2 mu_f N)        sign -
//   reloading X = (T - T** + 2 mu_f dN) / (2 mu_f N)       sign +
// T* and T** are the tangential forces at the last load reversals, moved
// with the normal force: T* += mu_f dN, T** -= mu_f dN. Under a constant N
// the loading curve is Mindlin–Deresiewicz's
//   T = mu_f N [1 - (1 - 2 k s / (3 mu_f N))^(3/2)],
// and unloading/reloading follow Masing's rule (the loading curve doubled),
// so a closed cycle returns to T*.
//
// The law is one-dimensional. In 3D it acts along the loading direction e
// (the direction of the first tangential increment, carried into the
// current tangent plane like F_t): T = F_t . e, the stage follows the sign
// of ds . e, and the whole increment vector ds gets the stiffness theta k.
// Unloading past -T* is loading in the opposite direction (e -> -e).
// This is granpack's 3D extension; the paper gives only the scalar form.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/types.h"

namespace granpack {

struct MicroslipState {
  enum Stage : std::uint8_t { Loading = 0, Unloading = 1, Reloading = 2 };
  Vec3 direction = Vec3::Zero();  // e, unit, in the tangent plane; zero before the first increment
  double reversal_unload = 0.0;   // T*  [N]
  double reversal_reload = 0.0;   // T** [N]
  double normal_previous = 0.0;   // elastic F_n at the previous evaluation [N]
  Stage stage = Loading;
  // The state as seen from the other grain of the pair (F_t and e flip; T is unchanged).
  MicroslipState swapped() const {
    MicroslipState s = *this;
    s.direction = -direction;
    return s;
  }
};

// Adds the increment of the tangential force on grain i to ft (already in
// the current tangent plane; state.direction too). k: no-slip stiffness
// dF_t/ds [N/m]; ds: tangential increment [m]; fn: elastic F_n now [N];
// mu: Coulomb coefficient (the cap itself is applied by the caller).
inline void microslip_increment(double k, const Vec3& ds, double fn, double mu, Vec3& ft, MicroslipState& state) {
  const double dN = fn - state.normal_previous;
  state.normal_previous = fn;
  const Vec3 trial = k * ds;
  const double limit = mu * fn;
  if (!(limit > 0.0)) {  // no friction limit to slip against: the no-slip spring
    ft += trial;
    return;
  }
  Vec3& e = state.direction;
  if (e.squaredNorm() == 0.0) {
    const double ds2 = ds.squaredNorm();
    if (ds2 == 0.0) return;
    e = ds / std::sqrt(ds2);
    state.stage = MicroslipState::Loading;
  }
  const double T = ft.dot(e);
  const double along = ds.dot(e);
  switch (state.stage) {
    case MicroslipState::Loading:
      if (along < 0.0) state.stage = MicroslipState::Unloading, state.reversal_unload = T;
      break;
    case MicroslipState::Unloading:
      if (along > 0.0) state.stage = MicroslipState::Reloading, state.reversal_reload = T;
      break;
    case MicroslipState::Reloading:
      if (along < 0.0)
        state.stage = MicroslipState::Unloading, state.reversal_unload = T;
      else if (T >= state.reversal_unload)
        state.stage = MicroslipState::Loading;
      break;
  }
  state.reversal_unload += mu * dN;
  state.reversal_reload -= mu * dN;
  if (trial.norm() < mu * dN) {  // the normal load grows faster: no microslip (eps = 1)
    ft += trial;
    return;
  }
  double X = 0.0, sign = 1.0;
  switch (state.stage) {
    case MicroslipState::Loading: X = (T + mu * dN) / limit; break;
    case MicroslipState::Unloading: X = (state.reversal_unload - T + 2.0 * mu * dN) / (2.0 * limit), sign = -1.0; break;
    case MicroslipState::Reloading: X = (T - state.reversal_reload + 2.0 * mu * dN) / (2.0 * limit); break;
  }
  const double theta = std::cbrt(std::clamp(1.0 - X, 0.0, 1.0));
  ft += theta * trial + (sign * mu * dN * (1.0 - theta)) * e;
  if (state.stage == MicroslipState::Unloading && ft.dot(e) <= -state.reversal_unload) {
    e = -e;  // the full reversal: loading the other way
    state.stage = MicroslipState::Loading;
  }
}

}  // namespace granpack

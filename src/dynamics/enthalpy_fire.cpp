#include "dynamics/enthalpy_fire.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "dynamics/parallel.h"
#include "dynamics/integrator.h"
#include "dynamics/time_step.h"

namespace granpack {

namespace {

struct CellScale {
  double length;  // d: the mean grain diameter [m]
  double mass;    // N <m> [kg]
};

CellScale cell_scale(const Particles& p) {
  double m = 0.0;
  for (double mi : p.mass) m += mi;
  return {2.0 * p.mean_radius(), m};
}

double frobenius(const Mat3& a, const Mat3& b) { return (a.array() * b.array()).sum(); }

// FIRE's mixing while the power is positive: u -> keep u + force F, with
// keep = 1 - alpha and force = alpha |u| / |F| (|u|^2 = v2, |F|^2 = f2).
struct Mixing {
  double keep = 1.0, force = 0.0;
};
Mixing mixing(double alpha, double v2, double f2) { return {1.0 - alpha, f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0}; }

// The half step back of FIRE 2.0 for the grains: x -> x - dt/2 u.
void grains_half_step_back(Particles& p, double dt) {
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] -= 0.5 * dt * p.velocity[i];
}

// ... and for the cell: its strain undone by dt/2 W, the grains carried affinely.
void cell_half_step_back(System& system, double dt, const Mat3& W) {
  Particles& p = system.particles();
  const Mat3 map = Mat3::Identity() - 0.5 * dt * W;
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] = map * p.position[i];
  system.cell().deform(-0.5 * dt * W);
}

}  // namespace

const char* to_string(CellFreedom c) {
  switch (c) {
    case CellFreedom::Fixed: return "fixed";
    case CellFreedom::Isotropic: return "isotropic";
    case CellFreedom::Relaxed: return "relaxed";
    case CellFreedom::Uniaxial: return "uniaxial";
  }
  return "?";
}

CellFreedom cell_freedom_from(const std::string& name) {
  for (CellFreedom c : {CellFreedom::Fixed, CellFreedom::Isotropic, CellFreedom::Relaxed, CellFreedom::Uniaxial})
    if (name == to_string(c)) return c;
  throw InputError(fmt::format("cell '{}': allowed are fixed, isotropic, relaxed, uniaxial", name));
}

void EnthalpyFireSettings::validate() const {
  if (cell != CellFreedom::Fixed && (!(target_pressure > 0.0) || !std::isfinite(target_pressure)))
    throw InputError(fmt::format("p_t = {}: the target pressure must be a finite number > 0", target_pressure));
  if (!(time_step > 0.0) || !std::isfinite(time_step)) throw InputError("enthalpy minimisation needs a time step > 0");
  if (!(max_strain_rate >= 0.0)) throw InputError(fmt::format("strain-rate cap {}: must be >= 0 [1/s]", max_strain_rate));
  if (!(dt_min_factor > 0.0 && dt_min_factor <= 1.0 && dt_max_factor >= 1.0))
    throw InputError("FIRE: dt_min must lie in (0, dt] and dt_max at or above dt");
  for (double cap : {max_step_times_frequency, max_step_times_frequency_spins})
    if (!(cap > 0.0 && cap < 2.0))
      throw InputError(fmt::format("FIRE: the cap on dt omega, {}, must lie in (0, 2) (semi-implicit Euler is unstable beyond)",
                                   cap));
}

EnthalpyFireState EnthalpyFireState::start(const EnthalpyFireSettings& s) {
  EnthalpyFireState st;
  st.dt = st.last_dt = s.time_step;
  st.alpha = s.alpha_start;
  return st;
}

Mat3 enthalpy_cell_force(const Mat3& stress, double volume, double target_pressure, CellFreedom cell, int dim) {
  Mat3 unit = Mat3::Identity();
  if (dim == 2) unit(2, 2) = 0.0;
  Mat3 G = volume * (stress - target_pressure * unit);
  if (dim == 2) {
    G.row(2).setZero();
    G.col(2).setZero();
  }
  switch (cell) {
    case CellFreedom::Fixed: return Mat3::Zero();
    case CellFreedom::Isotropic: return (G.trace() / dim) * unit;
    case CellFreedom::Relaxed: return 0.5 * (G + G.transpose());
    case CellFreedom::Uniaxial: {
      Mat3 axial = Mat3::Zero();
      axial(dim - 1, dim - 1) = G(dim - 1, dim - 1);
      return axial;
    }
  }
  return Mat3::Zero();
}

ForceSummary enthalpy_fire_step(System& system, const EnthalpyFireSettings& s, EnthalpyFireState& st, const ForceSummary& f) {
  Particles& p = system.particles();
  const std::size_t n = p.size();
  const int dim = system.dim();
  const bool spins = system.law().has_tangential();
  const CellScale scale = cell_scale(p);
  const double L2 = scale.length * scale.length;
  const Mat3 G = enthalpy_cell_force(f.stress, system.cell().volume(), s.target_pressure, s.cell, dim);
  Mat3& W = st.cell_velocity;

  // Power and norms of the grains (in m/s and N; spins as R w and T / R)
  // and, apart, of the cell (as d W and G / d).
  double power = 0.0, v2 = 0.0, f2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    power += p.force[i].dot(p.velocity[i]);
    v2 += p.velocity[i].squaredNorm();
    f2 += p.force[i].squaredNorm();
    if (spins) {
      power += p.torque[i].dot(p.omega[i]);
      v2 += (p.radius[i] * p.omega[i]).squaredNorm();
      f2 += (p.torque[i] / p.radius[i]).squaredNorm();
    }
  }
  const double cell_power = frobenius(G, W), cell_v2 = L2 * frobenius(W, W), cell_f2 = frobenius(G, G) / L2;
  const double dt_max = s.dt_max_factor * s.time_step, dt_min = s.dt_min_factor * s.time_step;
  Mixing grains;
  // Grains at rest without any force (a gas the cell is still compressing) are not going uphill.
  if (power > 0.0 || (f2 == 0.0 && v2 == 0.0)) {
    st.negatives_in_row = 0;
    grains = mixing(st.alpha, v2, f2);
    if (st.iteration - st.last_negative > static_cast<std::uint64_t>(s.delay)) {
      st.dt = std::min(st.dt * s.f_inc, dt_max);
      st.alpha *= s.f_alpha;
    }
  } else {
    st.last_negative = st.iteration;
    ++st.negatives_in_row;
    if (st.iteration >= static_cast<std::uint64_t>(s.delay)) {  // FIRE 2.0's initial delay
      st.alpha = s.alpha_start;
      if (st.dt * s.f_dec >= dt_min) st.dt *= s.f_dec;
    }
    if (!spins) grains_half_step_back(p, st.last_dt);
    for (auto& v : p.velocity) v.setZero();
    for (auto& w : p.omega) w.setZero();
  }
  // The cell stops on its own power: its generalised force is the sum over
  // every contact, so in a common power test each of its oscillations
  // would turn the total negative and reset every grain, and a large
  // packing did not converge
  // (bench/results/2026-12-25-choices-in-the-code.md, "The cell's own power test").
  Mixing cell;
  if (cell_power > 0.0) {
    cell = mixing(st.alpha, cell_v2, cell_f2);
  } else {
    if (!spins) cell_half_step_back(system, st.last_dt, W);
    W.setZero();
  }

  // Semi-implicit Euler: u += dt F/m, then the mixing, then the drift.
  const double dt = st.dt;
  const int threads = parallel_threads(n);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < n; ++i) {
    // One division per grain and quantity, not one per component (Eigen divides componentwise).
    const double dt_over_m = dt / p.mass[i];
    p.velocity[i] = grains.keep * (p.velocity[i] + dt_over_m * p.force[i]) + grains.force * p.force[i];
    if (spins) {
      const double dt_over_I = dt / p.inertia[i], inv_R2 = 1.0 / (p.radius[i] * p.radius[i]);
      p.omega[i] = grains.keep * (p.omega[i] + dt_over_I * p.torque[i]) + (grains.force * inv_R2) * p.torque[i];
    }
  }
  if (dim == 2) enforce_plane(p);
  W = cell.keep * (W + dt * G / (scale.mass * L2)) + cell.force * G / L2;
  const double fastest = W.cwiseAbs().maxCoeff();
  if (s.max_strain_rate > 0.0 && fastest > s.max_strain_rate) W *= s.max_strain_rate / fastest;

  const ForceSummary next = drift(system, dt, dt * W);
  st.last_dt = dt;
  ++st.iteration;
  // Never let the growing step outrun the stiffest contact.
  const TimeStepCheck check =
      check_time_step(st.dt, next, spins ? s.max_step_times_frequency_spins : s.max_step_times_frequency);
  if (!check.ok) st.dt = std::max(check.safe_dt, dt_min);
  end_step(system, next, dt);
  return next;
}

}  // namespace granpack

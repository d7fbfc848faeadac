#include "protocol/newton_polish.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "dynamics/step_monitor.h"
#include "measure/packing_measures.h"
#include "response/shifted_solve.h"
#include "response/stiffness.h"

namespace granpack {

namespace {

constexpr int kLineSearchHalvings = 12;
constexpr double kFirstShift = 1e-8, kLargestShift = 1e2;  // LM shifts of the unit-diagonal matrix
constexpr double kEnthalpyRoundOff = 1e-13;  // relative change of H below which round-off decides
constexpr int kRattlerSteps = 4;  // per iteration: each closes about 2/3 of a lone Hertz overlap
constexpr double kTightestCg = 1e-12, kLoosestCg = 1e-2;  // CG's relative residual per Newton step

// Unit strains the cell may take (empty: fixed).
std::vector<Mat3> cell_strains(CellFreedom cell, int dim) {
  Mat3 unit = Mat3::Identity();
  if (dim == 2) unit(2, 2) = 0.0;
  std::vector<Mat3> out;
  if (cell == CellFreedom::Isotropic) out.push_back(unit);
  if (cell == CellFreedom::Uniaxial) {
    Mat3 e = Mat3::Zero();
    e(dim - 1, dim - 1) = 1.0;
    out.push_back(e);
  }
  if (cell == CellFreedom::Relaxed)
    for (int a = 0; a < dim; ++a)
      for (int b = a; b < dim; ++b) {
        Mat3 e = Mat3::Zero();
        e(a, b) = e(b, a) = 1.0;
        out.push_back(e);
      }
  return out;
}

double frobenius(const Mat3& a, const Mat3& b) { return (a.array() * b.array()).sum(); }

// The network residual |F|^2 + |g/d|^2 the line search must lower.
double merit(const System& system, const std::vector<bool>& rattler, const std::vector<Mat3>& strains, double p_t) {
  const Particles& p = system.particles();
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!rattler[i]) r += p.force[i].squaredNorm();
  const Mat3 G = system.cell().volume() * (system.last_forces().stress - p_t * Mat3::Identity());
  const double d = 2.0 * p.mean_radius();
  for (const Mat3& e : strains) r += std::pow(frobenius(G, e) / d, 2);
  return r;
}

double enthalpy(const System& system, double p_t) { return system.elastic_energy() + p_t * system.cell().volume(); }

// Moves each rattler along its force by F_i / k_i (see the header).
void relax_rattlers(System& system, const std::vector<bool>& rattler) {
  const std::size_t n = system.size();
  if (std::none_of(rattler.begin(), rattler.end(), [](bool r) { return r; })) return;
  for (int step = 0; step < kRattlerSteps; ++step) {
    std::vector<double> k(n, 0.0);
    for (const ContactRecord& c : contact_records(system)) {
      k[c.i] += 0.5 * c.normal_stiffness;  // -dF_n/dr
      k[c.j] += 0.5 * c.normal_stiffness;
    }
    Particles& p = system.particles();
    bool moved = false;
    for (std::size_t i = 0; i < n; ++i)
      if (rattler[i] && k[i] > 0.0 && p.force[i].squaredNorm() > 0.0) {
        p.position[i] += p.force[i] / k[i];
        moved = true;
      }
    if (system.dim() == 2)
      for (auto& x : p.position) x.z() = 0.0;
    prime_forces(system);
    if (!moved) return;
  }
}

// Applies the strain sum_a lambda e_a E_a and the displacements lambda u.
void apply_step(System& system, const DofMap& dofs, const Eigen::VectorXd& u, const std::vector<Mat3>& strains,
                const Eigen::VectorXd& e, double lambda) {
  Mat3 de = Mat3::Zero();
  for (std::size_t a = 0; a < strains.size(); ++a) de += lambda * e(static_cast<Eigen::Index>(a)) * strains[a];
  Particles& p = system.particles();
  const Mat3 map = Mat3::Identity() + de;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.position[i] = map * p.position[i];
    for (int k = 0; k < 3; ++k)
      if (const int d = dofs.index[i][k]; d >= 0) p.position[i][k] += lambda * u(d);
  }
  if (!de.isZero(0.0)) system.cell().deform(de);
  prime_forces(system);
}

}  // namespace

double stress_deviation(const Mat3& stress, double p_t, CellFreedom cell, int dim) {
  switch (cell) {
    case CellFreedom::Fixed: return 0.0;
    case CellFreedom::Isotropic: return std::abs(stress.trace() / dim - p_t) / p_t;
    case CellFreedom::Uniaxial: return std::abs(stress(dim - 1, dim - 1) - p_t) / p_t;
    case CellFreedom::Relaxed: {
      double worst = 0.0;
      for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b) worst = std::max(worst, std::abs(stress(a, b) - (a == b ? p_t : 0.0)));
      return worst / p_t;
    }
  }
  return 0.0;
}

double force_ratio_floor(const System& system) {
  const Mat3& H = system.cell().matrix();
  double side = 0.0;
  for (int c = 0; c < system.dim(); ++c) side = std::max(side, H.col(c).norm());
  double xi = 0.0;
  std::size_t n = 0;
  for (const ContactRecord& c : contact_records(system)) {
    xi += c.overlap;
    ++n;
  }
  if (n == 0) return INFINITY;
  return 10.0 * std::numeric_limits<double>::epsilon() * side / (xi / static_cast<double>(n));
}

NewtonResult newton_polish(System& system, const NewtonSettings& s, const NewtonObserver& observer) {
  if (system.law().has_tangential()) throw InputError("the Newton polish is for frictionless packings");
  if (!(s.target_pressure > 0.0)) throw InputError(fmt::format("Newton polish: p_t = {} must be > 0", s.target_pressure));
  const int dim = system.dim();
  const std::size_t n = system.size();
  const std::vector<Mat3> strains = cell_strains(s.cell, dim);
  const auto nb = static_cast<Eigen::Index>(strains.size());
  NewtonResult r;
  prime_forces(system);
  NewtonProgress pr;
  // The lowest-ratio state within the round-off floor seen so far: near the
  // floor the steps only shuffle round-off, and a stall ends there.
  std::optional<System> within_floor;
  if (s.resume) {
    pr = *s.resume;
    if (s.resume_within_floor) within_floor = *s.resume_within_floor;
  } else {
    pr.floor = force_ratio_floor(system);
  }
  r.floor = pr.floor;
  const double force_target = std::max(s.force_tolerance, r.floor);
  for (;; ++pr.iteration) {
    if (s.at_iteration) s.at_iteration(system, pr, within_floor ? &*within_floor : nullptr);
    // The top of the iteration, for the safe points between its
    // factorisations: resuming there with the next shift is this iteration
    // going on (its rattler moves and matrix are redone the same way).
    const int solves_before = std::exchange(pr.solves_in_iteration, 0);
    const NewtonProgress at_top = pr;
    std::optional<System> top, floor_state_replaced;
    bool replaced_floor_state = false;
    if (s.at_iteration) top = system;
    const int it = pr.iteration;
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<ContactRecord> records = contact_records(system);
    const PackingMeasures m = measure_packing(system, records);
    r.force_ratio = m.unbalanced_force_ratio;
    r.stress_deviation = stress_deviation(m.stress, s.target_pressure, s.cell, dim);
    const bool stress_ok = r.stress_deviation <= s.pressure_tolerance;
    if (r.force_ratio <= s.force_tolerance && stress_ok) {
      r.converged = true;
      return r;
    }
    // Round-off: no longer falling, and within the floor.
    if (r.force_ratio <= force_target && stress_ok && r.force_ratio > 0.5 * pr.previous_ratio) {
      r.converged = r.at_floor = true;
      return r;
    }
    if (r.force_ratio <= force_target && stress_ok && r.force_ratio < pr.within_floor_ratio) {
      if (s.at_iteration) {
        floor_state_replaced = std::move(within_floor);
        replaced_floor_state = true;
      }
      within_floor = system;
      pr.within_floor_ratio = r.force_ratio;
    }
    pr.best.emplace_back(std::min(r.force_ratio, pr.best.empty() ? INFINITY : pr.best.back().first),
                         std::min(r.stress_deviation, pr.best.empty() ? INFINITY : pr.best.back().second));
    if (it >= s.stall_iterations) {
      const auto& [ratio_then, stress_then] = pr.best[static_cast<std::size_t>(it - s.stall_iterations)];
      if (r.force_ratio > 0.1 * ratio_then && r.stress_deviation > 0.1 * stress_then) {
        if (within_floor) {
          system = std::move(*within_floor);
          r.force_ratio = pr.within_floor_ratio;
          r.stress_deviation = stress_deviation(system.last_forces().stress, s.target_pressure, s.cell, dim);
          r.converged = r.at_floor = true;
          return r;
        }
        r.stalled = true;
        r.diagnosis = fmt::format("Newton polish stalled: {} iterations took the force ratio from {:.3g} to {:.3g} and the "
                                  "stress deviation from {:.3g} to {:.3g} (no tenfold fall)",
                                  s.stall_iterations, ratio_then, r.force_ratio, stress_then, r.stress_deviation);
        return r;
      }
    }
    pr.previous_ratio = r.force_ratio;

    const std::vector<bool>& rattler = m.coordination.is_rattler;
    relax_rattlers(system, rattler);
    const std::vector<ContactRecord> now = contact_records(system);
    std::vector<ContactStiffness> contacts;
    for (ContactStiffness& c : linearise_contacts(system, now, 0.0))
      if (!rattler[c.i] && !rattler[c.j]) contacts.push_back(c);
    const DofMap dofs = DofMap::build(dim, false, n, rattler, true);
    NewtonIteration log;
    log.iteration = it;
    log.solves = solves_before;
    log.force_ratio = r.force_ratio;
    log.stress_deviation = r.stress_deviation;
    log.dofs = static_cast<std::size_t>(dofs.count);
    log.rattlers = m.coordination.rattlers;
    if (dofs.count == 0 || contacts.empty()) {
      r.indefinite = true;
      r.diagnosis = "Newton polish: no rigid network to polish (every grain a rattler)";
      return r;
    }
    const Eigen::SparseMatrix<double> K = stiffness_matrix(contacts, dofs);
    Eigen::VectorXd scale(dofs.count);
    for (int k = 0; k < dofs.count; ++k) scale(k) = K.coeff(k, k) > 0.0 ? 1.0 / std::sqrt(K.coeff(k, k)) : 0.0;
    if (scale.minCoeff() == 0.0) {
      r.indefinite = true;
      r.diagnosis = "Newton polish: a network grain has no stiffness along one of its directions";
      return r;
    }
    // Right-hand sides: the grain forces and the unit-strain force fields.
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(dofs.count, 1 + nb);
    const Particles& p = system.particles();
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k)
        if (const int d = dofs.index[i][k]; d >= 0) rhs(d, 0) = p.force[i][k];
    if (nb > 0) rhs.rightCols(nb) = affine_forces(contacts, dofs, strains);
    // Levenberg–Marquardt: the Jacobi-scaled matrix (unit diagonal) plus
    // shift I, the smallest shift from the last one up that it solves.
    const Eigen::SparseMatrix<double> Ks = scale.asDiagonal() * K * scale.asDiagonal();
    const Eigen::MatrixXd scaled_rhs = scale.asDiagonal() * rhs;
    // Inexact Newton: CG solves only as far as this step can use, a tenth
    // of the fall the residuals still need (within [kTightestCg, kLoosestCg]).
    ShiftedSolveSettings linear = s.linear;
    linear.cg_tolerance = std::clamp(
        0.1 * std::min(force_target / r.force_ratio, r.stress_deviation > 0.0 ? s.pressure_tolerance / r.stress_deviation : 1.0),
        kTightestCg, kLoosestCg);
    ShiftedSolver solver(Ks, dim, linear);
    double shift = pr.lm_shift;
    std::optional<Eigen::MatrixXd> solved;
    StepMonitor* monitor = active_step_monitor();
    for (;;) {
      solved = solver.solve(shift, scaled_rhs);
      ++log.solves;
      if (solved) {
        if (monitor) monitor->after_newton_solve();
        break;
      }
      shift = shift > 0.0 ? 10.0 * shift : kFirstShift;
      if (shift > kLargestShift) {
        r.indefinite = true;
        r.diagnosis = fmt::format("Newton polish: the stiffness matrix ({} dofs) is not solved even with a shift of {:.0g}",
                                  dofs.count, kLargestShift);
        return r;
      }
      if (s.at_iteration) {
        NewtonProgress retry = at_top;
        retry.lm_shift = shift;
        retry.solves_in_iteration = log.solves;
        const std::optional<System>& floor_state = replaced_floor_state ? floor_state_replaced : within_floor;
        s.at_iteration(*top, retry, floor_state ? &*floor_state : nullptr);
      }
      if (monitor) monitor->after_newton_solve();
    }
    log.shift = shift;
    log.solver = solver.solver();
    log.cg_iterations = solver.cg_iterations();
    log.factor_bytes = solver.factor_bytes();
    const Eigen::MatrixXd sol = scale.asDiagonal() * *solved;
    Eigen::VectorXd u = sol.col(0), e = Eigen::VectorXd::Zero(nb);
    if (nb > 0) {
      const Eigen::MatrixXd fE = rhs.rightCols(nb), B = sol.rightCols(nb);
      Eigen::MatrixXd A = affine_energy_matrix(contacts, strains);
      const double V = system.cell().volume();
      Mat3 unit = Mat3::Identity();
      if (dim == 2) unit(2, 2) = 0.0;
      const Mat3 G = V * (system.last_forces().stress - s.target_pressure * unit);
      Eigen::VectorXd g(nb);
      for (Eigen::Index a = 0; a < nb; ++a) {
        const auto& Ea = strains[static_cast<std::size_t>(a)];
        g(a) = frobenius(G, Ea);
        for (Eigen::Index b = 0; b < nb; ++b) {
          const auto& Eb = strains[static_cast<std::size_t>(b)];
          A(a, b) += s.target_pressure * V * (Ea.trace() * Eb.trace() - (Ea * Eb).trace());
        }
      }
      Eigen::MatrixXd schur = A - fE.transpose() * B;
      Eigen::LLT<Eigen::MatrixXd> llt(schur);
      for (double cell_shift = std::max(shift, kFirstShift); llt.info() != Eigen::Success; cell_shift *= 10.0) {
        if (cell_shift > kLargestShift) {
          r.indefinite = true;
          r.diagnosis = "Newton polish: the relaxed cell stiffness is not positive definite (the packing is unstable "
                        "at this pressure)";
          return r;
        }
        llt.compute(schur + cell_shift * Eigen::MatrixXd(A.diagonal().cwiseAbs().asDiagonal()));
      }
      e = llt.solve(g + fE.transpose() * u);
      u += B * e;
      log.strain = e.cwiseAbs().maxCoeff();
    }
    // Backtracking line search: the enthalpy must fall; where round-off
    // hides its change, the network residual must.
    const double h_before = enthalpy(system, s.target_pressure);
    const double before = merit(system, rattler, strains, s.target_pressure);
    const System start = system;
    double lambda = 1.0;
    for (int h = 0; h <= kLineSearchHalvings; ++h, lambda *= 0.5) {
      apply_step(system, dofs, u, strains, e, lambda);
      const double h_after = enthalpy(system, s.target_pressure);
      const bool lost_in_round_off = std::abs(h_after - h_before) <= kEnthalpyRoundOff * std::abs(h_before);
      if (lost_in_round_off ? merit(system, rattler, strains, s.target_pressure) < before : h_after < h_before) break;
      system = start;
      if (h == kLineSearchHalvings) lambda = 0.0;
    }
    pr.lm_shift = lambda == 1.0 ? (shift > kFirstShift ? shift / 10.0 : 0.0) : std::max(kFirstShift, 10.0 * shift);
    log.step_fraction = lambda;
    if (lambda == 0.0) prime_forces(system);
    log.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.iterations.push_back(log);
    if (observer) observer(log);
    if (lambda == 0.0 && r.force_ratio <= force_target && stress_ok) {
      r.converged = r.at_floor = true;  // no step lowers the residual: round-off
      return r;
    }
    if (lambda == 0.0) {
      r.diagnosis = fmt::format("Newton polish: no step along the Newton direction lowers the residual (force ratio {:.3g})",
                                r.force_ratio);
      r.indefinite = true;
      return r;
    }
  }
}

PolishOutcome newton_with_fire_fallback(System& system, const NewtonSettings& settings, double first_fire_tolerance,
                                        const FireFallback& fire, const NewtonObserver& observer,
                                        const PolishCheckpoint& at_newton_iteration,
                                        const PolishProgress* resume, const System* resume_within_floor) {
  constexpr double kTighterFire = 100.0;
  PolishProgress pp = resume ? *resume : PolishProgress{.fire_tolerance = first_fire_tolerance, .in_fire = false, .newton = {}};
  bool resumed_in_fire = resume && resume->in_fire;
  NewtonSettings ns = settings;
  if (resume && !resume->in_fire) {
    ns.resume = &resume->newton;
    ns.resume_within_floor = resume_within_floor;
  }
  ns.at_iteration = [&](const System& state, const NewtonProgress& newton, const System* within_floor) {
    pp.in_fire = false;
    pp.newton = newton;
    if (at_newton_iteration) at_newton_iteration(state, pp, within_floor);
  };
  PolishOutcome out;
  for (;;) {
    if (!resumed_in_fire) {
      out.last = newton_polish(system, ns, observer);
      ns.resume = nullptr;
      ns.resume_within_floor = nullptr;
      if (out.last.converged) {
        out.converged = true;
        return out;
      }
      if (pp.fire_tolerance <= out.last.floor) {
        out.diagnosis = fmt::format("{} (after FIRE to the round-off floor {:.2g} of the force ratio)", out.last.diagnosis,
                                    out.last.floor);
        return out;
      }
      pp.fire_tolerance = std::max(pp.fire_tolerance / kTighterFire, out.last.floor);
      pp.in_fire = true;
      pp.newton = {};
    }
    const NewtonResult* last = resumed_in_fire ? nullptr : &out.last;
    resumed_in_fire = false;
    if (!fire(pp.fire_tolerance, last, pp)) {
      out.fire_failed = true;
      return out;
    }
  }
}

}  // namespace granpack

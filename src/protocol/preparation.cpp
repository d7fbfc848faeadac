#include "protocol/preparation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "measure/packing_measures.h"
#include "protocol/preparation_progress.h"

namespace granpack {

namespace {

constexpr double kMinIncrement = 1e-8;        // smallest compression increment (linear strain)
// A relaxed p below this fraction of p_t counts as "not yet jammed enough":
// compression simply goes on, so the relaxation need not wait for p -> 0.
constexpr double kUnjammedPressure = 0.1;
constexpr std::uint64_t kServoCheck = 100;    // steps between servo convergence checks
constexpr double kServoUnjammed = 1e-3;       // FIRE servo: relaxed p below this fraction of p_t has unjammed
constexpr int kMaxCellCorrections = 200;      // FIRE servo

Mat3 isotropic(int dim) {
  Mat3 unit = Mat3::Identity();
  if (dim == 2) unit(2, 2) = 0.0;
  return unit;
}

class Preparation {
 public:
  Preparation(System& system, const PreparationSettings& s, const PreparationObserver& observer, CheckpointSink* sink,
              PreparationResume* resume)
      : system_(system), s_(s), observer_(observer), dim_(system.dim()), sink_(sink), resume_(resume) {}

  PreparationResult run() {
    validate();
    if (resume_ != nullptr) {
      st_ = preparation_progress_from(resume_->progress);
      if (observer_)
        for (const TrajectoryPoint& p : r_.trajectory) observer_(p);
    } else {
      st_.increment = s_.initial_increment;
    }
    const bool compressing = st_.stage == "compress" || st_.stage == "trial";
    if (compressing && !compress()) return r_;
    const bool done = s_.protocol == PrepProtocol::Relax ? relax_at_fixed_cell()
                      : s_.relaxer == Relaxer::Fire      ? fire_servo()
                                                         : damped_servo();
    if (!done) return r_;
    record(system_, "final");
    r_.converged = true;
    const TrajectoryPoint& last = r_.trajectory.back();
    r_.pressure = last.pressure;
    r_.unbalanced_force_ratio = last.unbalanced_force_ratio;
    return r_;
  }

 private:
  void validate() const {
    if (!(s_.target_pressure > 0.0)) throw InputError(fmt::format("p = {}: the target pressure must be > 0", s_.target_pressure));
    if (!(s_.time_step > 0.0)) throw InputError("preparation needs a time step > 0");
    if (!(s_.compression_rate > 0.0)) throw InputError(fmt::format("compression rate = {}: must be > 0 [1/s]", s_.compression_rate));
    if (!(s_.compression_rate * s_.time_step < 1e-3))
      throw InputError(fmt::format("compression rate = {} /s: more than 1e-3 strain per step at dt = {} s", s_.compression_rate, s_.time_step));
    if (!(s_.pressure_tolerance > 0.0) || !(s_.force_tolerance > 0.0) || !(s_.stage_force_tolerance > 0.0))
      throw InputError("tolerances must be > 0");
    if (s_.relaxer == Relaxer::Fire && system_.law().has_tangential())
      throw InputError("--relaxer fire is for frictionless preparation; use the damped dynamics with --friction on");
  }

  // The progress as a checkpoint stores it, entering at `stage` (inside a
  // relaxation when `relaxation` is given).
  nlohmann::json progress(const char* stage, const RelaxProgress* relaxation = nullptr) {
    PreparationProgress p = st_;
    p.stage = stage;
    p.in_relaxation = relaxation != nullptr;
    if (relaxation) p.relaxation = *relaxation;
    return progress_json(p);
  }

  // The resumed relaxation of `stage`, once (nullptr: start afresh).
  const RelaxProgress* take_resumed_relaxation(const char* stage) {
    if (resume_ == nullptr || !st_.in_relaxation || st_.stage != stage) return nullptr;
    st_.in_relaxation = false;
    return &st_.relaxation;
  }

  std::uint64_t budget_left() const { return s_.max_steps > r_.steps ? s_.max_steps - r_.steps : 0; }

  bool fail(const std::string& why) {
    r_.diagnosis = why;
    record(system_, "final");
    r_.pressure = r_.trajectory.back().pressure;
    r_.unbalanced_force_ratio = r_.trajectory.back().unbalanced_force_ratio;
    return false;
  }

  void record(const System& sys, const char* stage) {
    const PackingMeasures m = measure_packing(sys);
    const TrajectoryPoint p{r_.steps, stage, m.pressure, m.packing_fraction, m.coordination.Z,
                            m.coordination.Z_nonrattler, m.unbalanced_force_ratio};
    r_.trajectory.push_back(p);
    if (observer_) observer_(p);
  }

  // unjammed_fraction: a relaxed p below this fraction of p_t ends the
  // relaxation as unjammed (0: never). `stage` names the checkpoints taken
  // inside it (with `accepted` as extra state: a trial increment).
  RelaxResult relax_here(System& sys, double tolerance, double unjammed_fraction, const char* stage,
                         const System* accepted = nullptr,
                         std::uint64_t max_steps = std::numeric_limits<std::uint64_t>::max()) {
    RelaxSettings rs;
    rs.method = s_.relaxer;
    rs.time_step = s_.time_step;
    rs.damping = s_.damping;
    rs.force_tolerance = tolerance;
    rs.pressure_floor = unjammed_fraction * s_.target_pressure;
    rs.max_steps = std::min(budget_left(), max_steps);
    rs.resume = take_resumed_relaxation(stage);
    const ExtraStates extras = accepted ? ExtraStates{{"accepted", accepted}} : ExtraStates{};
    rs.at_check = [&](const RelaxProgress& rp) { checkpoint_if_due(sink_, sys, [&] { return progress(stage, &rp); }, extras); };
    const RelaxResult rr = relax(sys, rs);
    r_.steps += rr.steps;
    return rr;
  }

  // Compresses by `increment` (linear strain) at the compression rate.
  void compress_by(System& sys, double increment) {
    const double per_step = s_.compression_rate * s_.time_step;
    const auto n = static_cast<std::uint64_t>(std::ceil(increment / per_step));
    const Mat3 de = -(increment / static_cast<double>(n)) * isotropic(dim_);
    for (std::uint64_t k = 0; k < n; ++k) velocity_verlet_step(sys, s_.time_step, de, s_.damping);
    r_.steps += n;
  }

  // Stage 1. Returns false (with a diagnosis) when the budget runs out.
  bool compress() {
    while (true) {
      System trial = system_;
      if (st_.stage == "trial" && resume_ != nullptr) {  // re-enter the trial's relaxation
        trial = std::move(system_);
        system_ = std::move(resume_->extras.at("accepted"));
      } else {
        checkpoint_if_due(sink_, system_, [&] { return progress("compress"); });
        if (budget_left() == 0) return fail(fmt::format("step budget {} spent during the compression", s_.max_steps));
        compress_by(trial, st_.increment);
        record(trial, "compress");
      }
      // A relaxation cut short by stage_max_steps still tells whether the
      // increment overshot; slow compression only needs the trend.
      const RelaxResult rr = relax_here(trial, s_.stage_force_tolerance, kUnjammedPressure, "trial", &system_, s_.stage_max_steps);
      st_.stage = "compress";
      record(trial, "relaxed");
      const double p = rr.unjammed ? 0.0 : rr.pressure;
      if (p > s_.overshoot_factor * s_.target_pressure && st_.increment > kMinIncrement) {
        st_.increment = std::max(kMinIncrement, st_.increment / 4.0);  // undo: retry from the accepted state
        ++r_.rejected_increments;
        continue;
      }
      system_ = std::move(trial);
      ++r_.compression_increments;
      st_.strain += st_.increment;
      if (p <= 0.0) {
        st_.unjammed_strain = st_.strain;
        continue;
      }
      st_.jammed.push_back({st_.strain, p});
      if (p >= s_.target_pressure) break;
      st_.increment = next_increment(st_.unjammed_strain, st_.increment);
    }
    st_.bulk_stiffness = estimate_stiffness(st_.unjammed_strain);
    return true;
  }

  // Hertz: p^(2/3) grows linearly with the compression beyond jamming;
  // aim 5 % past p_t so that the next increment usually ends stage 1.
  double next_increment(double unjammed_strain, double increment) const {
    auto p23 = [](double p) { return std::cbrt(p * p); };
    const auto& [e1, p1] = st_.jammed.back();
    double slope = p23(p1) / std::max(e1 - unjammed_strain, kMinIncrement);
    if (st_.jammed.size() >= 2) {
      const auto& [e0, p0] = st_.jammed[st_.jammed.size() - 2];
      slope = (p23(p1) - p23(p0)) / (e1 - e0);
    }
    if (!(slope > 0.0)) return increment;
    return std::clamp(1.05 * (p23(s_.target_pressure) - p23(p1)) / slope, kMinIncrement, s_.initial_increment);
  }

  // dp / d(volumetric strain) at the last jammed point: the secant of the
  // last two jammed points, or from p ~ (e - e_J)^(3/2) with e_J bounded by
  // the last unjammed state.
  double estimate_stiffness(double unjammed_strain) const {
    const auto& [e1, p1] = st_.jammed.back();
    if (st_.jammed.size() >= 2) {
      const auto& [e0, p0] = st_.jammed[st_.jammed.size() - 2];
      if (p1 > p0) return (p1 - p0) / (dim_ * (e1 - e0));
    }
    return 1.5 * p1 / (dim_ * std::max(e1 - unjammed_strain, kMinIncrement));
  }

  bool relax_at_fixed_cell() {
    const RelaxResult rr = relax_here(system_, s_.force_tolerance, 0.0, "relax");
    if (!rr.converged)
      return fail(fmt::format("relaxation at fixed cell did not reach the force tolerance {:.3g} (ratio {:.3g}) within the budget",
                              s_.force_tolerance, rr.unbalanced_force_ratio));
    return true;
  }

  bool within_tolerance(double p, double unbalanced) const {
    return std::abs(p - s_.target_pressure) / s_.target_pressure < s_.pressure_tolerance && unbalanced < s_.force_tolerance;
  }

  // Servo with the damped dynamics: de per step = c (p - p_t) / (D K), i.e.
  // g = c / (D K dt) in d(eps)/dt = g (p - p_t); c sets how much of the gap
  // one step closes, K is the measured bulk stiffness.
  bool damped_servo() {
    const Mat3 unit = isotropic(dim_);
    const double max_step = s_.compression_rate * s_.time_step;
    ForceSummary f;
    std::uint64_t k = 0;
    if (st_.stage == "damped_servo" && resume_ != nullptr) {
      k = st_.servo_step;
      f = st_.servo_forces;
    } else {
      f = prime_forces(system_);
    }
    for (;; ++k) {
      if (k % kServoCheck == 0) {
        checkpoint_if_due(sink_, system_, [&] {
          st_.servo_step = k;
          st_.servo_forces = f;
          return progress("damped_servo");
        });
        const double unbalanced = current_unbalanced_force_ratio(system_);
        if (k % (10 * kServoCheck) == 0) record(system_, "servo");
        if (within_tolerance(f.pressure(dim_), unbalanced)) return true;
        if (budget_left() == 0)
          return fail(fmt::format("step budget {} spent in the servo: |p - p_t|/p_t = {:.3g} (tolerance {:.3g}), "
                                  "unbalanced force ratio {:.3g} (tolerance {:.3g})",
                                  s_.max_steps, std::abs(f.pressure(dim_) - s_.target_pressure) / s_.target_pressure,
                                  s_.pressure_tolerance, unbalanced, s_.force_tolerance));
      }
      const double gap = f.pressure(dim_) - s_.target_pressure;
      const double de = std::clamp(s_.servo_closure_per_step * gap / (dim_ * st_.bulk_stiffness), -max_step, max_step);
      f = velocity_verlet_step(system_, s_.time_step, de * unit, s_.damping);
      ++r_.steps;
    }
  }

  // FIRE has no physical time: relax at fixed cell, then correct the cell.
  // The correction is Hertz-consistent: with K = dp/d(eps_vol) the packing
  // is eps_x = (3/2) p / K (volumetric) past jamming, and p_t needs
  // eps_x (p_t / p)^(2/3), so the step can never expand the packing past
  // jamming. Should the packing still unjam (p below kServoUnjammed p_t;
  // stage 1 may end on a state that was still relaxing), half of the last
  // expansion is undone, or, without one, it is compressed by the Hertz
  // excess that p_t needs.
  bool fire_servo() {
    const Mat3 unit = isotropic(dim_);
    if (st_.stage != "fire_servo" || resume_ == nullptr) st_.iteration = 0;
    for (; st_.iteration < kMaxCellCorrections; ++st_.iteration) {
      const RelaxResult rr = relax_here(system_, s_.force_tolerance, kServoUnjammed, "fire_servo");
      record(system_, "servo");
      if (!rr.converged) return fail(fmt::format("FIRE did not reach the force tolerance {:.3g} within the budget", s_.force_tolerance));
      double de;
      if (rr.unjammed) {  // recompress: undo half the last expansion, or go the Hertz excess for p_t
        de = -(st_.last_de > 0.0 ? 0.5 * st_.last_de : 1.5 * s_.target_pressure / st_.bulk_stiffness / dim_);
      } else {
        const double p = rr.pressure;
        if (within_tolerance(p, rr.unbalanced_force_ratio)) return true;
        if (st_.iteration > 0 && st_.last_p > 0.0 && st_.servo_strain != st_.last_strain &&
            (p - st_.last_p) / (st_.last_strain - st_.servo_strain) > 0.0)
          st_.bulk_stiffness = (p - st_.last_p) / (dim_ * (st_.last_strain - st_.servo_strain));
        st_.last_p = p;
        st_.last_strain = st_.servo_strain;
        const double excess = 1.5 * p / st_.bulk_stiffness;  // volumetric strain past jamming
        de = excess * (1.0 - std::cbrt(s_.target_pressure * s_.target_pressure / (p * p))) / dim_;
      }
      st_.servo_strain += de;
      st_.last_de = de;
      velocity_verlet_step(system_, s_.time_step, de * unit, GlobalDamping{});
      ++r_.steps;
    }
    return fail(fmt::format("FIRE servo: the pressure did not settle within {} cell corrections", kMaxCellCorrections));
  }

  System& system_;
  const PreparationSettings& s_;
  const PreparationObserver& observer_;
  const int dim_;
  CheckpointSink* sink_;
  PreparationResume* resume_;
  PreparationProgress st_;
  PreparationResult& r_ = st_.result;
};

}  // namespace

PreparationResult prepare_packing(System& system, const PreparationSettings& settings, const PreparationObserver& observer,
                                  CheckpointSink* checkpoints, PreparationResume* resume) {
  return Preparation(system, settings, observer, checkpoints, resume).run();
}

}  // namespace granpack

#include "protocol/preparation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "core/error.h"
#include "contact/pair_kernel.h"
#include "measure/packing_measures.h"
#include "protocol/enthalpy_minimization.h"
#include "protocol/jamming_estimate.h"
#include "protocol/newton_polish.h"
#include "protocol/preparation_checkpoint.h"

namespace granpack {

namespace {

constexpr double kMinIncrement = 1e-8;        // smallest compression increment (linear strain)
// A relaxed p below this fraction of p_t counts as "not yet jammed enough":
// compression simply goes on, so the relaxation need not wait for p -> 0.
constexpr double kUnjammedPressure = 0.1;
constexpr std::uint64_t kServoCheck = 100;    // steps between servo convergence checks
constexpr std::uint64_t kFireRecordEvery = 1000;  // FIRE iterations between trajectory points
// The quench (docs/preparation.md "Why a quench"): near jamming, FIRE at
// fixed pressure creeps for a long time as the packing compacts
// (bench/results/2026-12-25-choices-in-the-code.md, "The creep near jamming").
// A packing jammed deep (mean xi / R = kQuenchOverlap) and then decompressed
// by kDecompression per stage, each relaxed to kDecompressionTolerance, is
// near its minimum when p reaches p_t.
constexpr double kQuenchOverlap = 5e-3;
constexpr double kDecompression = 10.0;
constexpr double kQuenchTolerance = 1e-3, kQuenchStressTolerance = 1e-2;
constexpr double kDecompressionTolerance = 1e-5, kDecompressionStressTolerance = 1e-3;
// Frictionless FIRE stages hand on a stalled state (protocol/
// enthalpy_minimization.h): once the mean force ratio over kFireStallWindow
// iterations is at most kHandOverRatio and not half that of the window
// before, the next stage, or the Newton polish, starts from it. At N = 10^5
// the stages wander near a force ratio of 1e-4 through rearrangements,
// somewhere in the packing at almost every moment
// (bench/results/2026-12-25-prepare-n100000-newton.md); smaller packings
// reach their tolerances before a window ends.
constexpr double kHandOverRatio = 1e-3;
constexpr std::uint64_t kFireStallWindow = 20000;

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
      st_ = progress_from<PreparationProgress>(resume_->progress);
      if (observer_)
        for (const TrajectoryPoint& p : r_.trajectory) observer_(p);
    } else {
      st_.increment = s_.initial_increment;
      if (enthalpy_path()) st_.stage = "enthalpy_fire";
    }
    const bool compressing = st_.stage == "compress" || st_.stage == "trial";
    if (compressing && !compress()) return r_;
    const bool done = enthalpy_path()                    ? minimise_enthalpy()
                      : s_.protocol == PrepProtocol::Relax ? relax_at_fixed_cell()
                                                           : damped_servo();
    if (done) record(system_, "final");
    judge();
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
    if (!(s_.fire_force_tolerance > 0.0) || !(s_.fire_stress_tolerance > 0.0)) throw InputError("FIRE tolerances must be > 0");
    tolerances().validate();
    if (s_.cell == CellFreedom::Uniaxial && !enthalpy_path())
      throw InputError("the uniaxial cell belongs to the enthalpy minimisation (relaxer fire, protocol servo)");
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
    return false;
  }

  bool enthalpy_path() const { return s_.relaxer == Relaxer::Fire && s_.protocol == PrepProtocol::Servo; }
  bool polishes() const { return s_.relaxer == Relaxer::Fire && s_.newton_polish && !system_.law().has_tangential(); }

  // The verdict's tolerances: a Newton polish stopped by round-off is judged at its floor (and says so).
  EquilibriumTolerances tolerances() const {
    return {s_.pressure_tolerance, std::max(s_.force_tolerance, r_.round_off_floor), s_.force_tolerance, s_.backbone_floor};
  }

  // The one verdict (measure/equilibrium.h) on the final state.
  void judge() {
    const PackingMeasures m = measure_packing(system_);
    const std::optional<double> target =
        s_.protocol == PrepProtocol::Servo ? std::optional<double>(s_.target_pressure) : std::nullopt;
    r_.verdict = equilibrium_verdict(system_, m, target, tolerances(), s_.cell == CellFreedom::Uniaxial ? dim_ - 1 : -1);
    r_.pressure = m.pressure;
    r_.unbalanced_force_ratio = m.unbalanced_force_ratio;
    r_.converged = r_.diagnosis.empty() && r_.verdict.at_equilibrium;
    if (r_.diagnosis.empty() && !r_.converged) r_.diagnosis = "not at equilibrium: " + r_.verdict.summary();
  }

  void record(const System& sys, const char* stage) { record(measure_packing(sys), stage); }
  void record(const PackingMeasures& m, const char* stage) {
    const TrajectoryPoint p{r_.steps, stage, m.pressure, m.packing_fraction, m.coordination.Z,
                            m.coordination.Z_nonrattler, m.unbalanced_force_ratio};
    r_.trajectory.push_back(p);
    if (observer_) observer_(p);
  }

  // unjammed_fraction: a relaxed p below this fraction of p_t ends the
  // relaxation as unjammed (0: never). `stage` names the checkpoints taken
  // inside it (with `accepted` as extra state: a trial increment).
  // `settles`: the relaxation may also end once p has settled (RelaxSettings::settle_window).
  RelaxResult relax_here(System& sys, double tolerance, double unjammed_fraction, const char* stage,
                         const System* accepted = nullptr, bool settles = false) {
    RelaxSettings rs;
    rs.method = s_.relaxer;
    rs.time_step = s_.time_step;
    rs.damping = s_.damping;
    rs.force_tolerance = tolerance;
    rs.pressure_floor = unjammed_fraction * s_.target_pressure;
    rs.max_steps = budget_left();
    if (settles) settle_over_four_damping_times(rs, s_.settle_tolerance);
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
      // A relaxation whose pressure has settled tells whether the increment
      // overshot; slow compression only needs the trend.
      const RelaxResult rr = relax_here(trial, s_.stage_force_tolerance, kUnjammedPressure, "trial", &system_, true);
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
      if (take_relaxed_pressure(p)) break;
    }
    st_.bulk_stiffness = estimate_stiffness(st_.unjammed_strain);
    return true;
  }

  // Stage 1's record of the relaxed pressure p at the current strain: below
  // jamming (p = 0) the last unjammed strain, above it a jammed point and
  // the next increment. True once p has reached p_t.
  bool take_relaxed_pressure(double p) {
    if (p <= 0.0) {
      st_.unjammed_strain = st_.strain;
      return false;
    }
    st_.jammed.push_back({st_.strain, p});
    if (p >= s_.target_pressure) return true;
    st_.increment = next_increment(st_.unjammed_strain, st_.increment);
    return false;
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

  // Protocol relax, stage 2: the packing stage 1 left at p >= p_t, relaxed
  // there only as far as the increment's outcome needed, relaxed at fixed
  // cell to the force tolerance. Near jamming that can take the load away:
  // the compressed state was held up by its own unbalanced forces, and some
  // seeds relaxed to p ~ 0 and crawled there
  // (bench/results/2026-12-25-choices-in-the-code.md, "The relax protocol's lost loads").
  // Where the relaxed p falls below p_t / overshoot_factor (the relaxation
  // ends early below kUnjammedPressure p_t), stage 1 goes on from the
  // relaxed state, so that p ends within a factor overshoot_factor of p_t on
  // either side.
  bool relax_at_fixed_cell() {
    while (true) {
      const RelaxResult rr = relax_here(system_, s_.force_tolerance, kUnjammedPressure, "relax");
      if (!rr.converged)
        return fail(fmt::format("relaxation at fixed cell did not reach the force tolerance {:.3g} (ratio {:.3g}) within the budget",
                                s_.force_tolerance, rr.unbalanced_force_ratio));
      const double p = rr.unjammed ? 0.0 : rr.pressure;
      if (p >= s_.target_pressure / s_.overshoot_factor) return true;
      record(system_, "relaxed");
      // The points of stage 1 were relaxed less: the extrapolation starts afresh from this one.
      st_.jammed.clear();
      take_relaxed_pressure(p);
      if (!compress()) return false;
    }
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
        const PackingMeasures m = measure_packing(system_);
        if (k % (10 * kServoCheck) == 0) record(m, "servo");
        const EquilibriumVerdict v = equilibrium_verdict(system_, m, s_.target_pressure, tolerances());
        if (v.at_equilibrium) return true;
        if (budget_left() == 0) return fail(fmt::format("step budget {} spent in the servo: {}", s_.max_steps, v.summary()));
      }
      const double gap = f.pressure(dim_) - s_.target_pressure;
      const double de = std::clamp(s_.servo_closure_per_step * gap / (dim_ * st_.bulk_stiffness), -max_step, max_step);
      f = velocity_verlet_step(system_, s_.time_step, de * unit, s_.damping);
      ++r_.steps;
    }
  }

  // FIRE at pressure p to the force ratio `tolerance`, its checkpoints
  // entering at `stage` ("enthalpy_fire": a stage of the minimisation;
  // "polish_fire": a fallback of the Newton polish).
  bool fire_to(double p, double force_tolerance, double stress_tolerance, const char* stage) {
    EnthalpyMinimizationSettings ms;
    ms.fire.target_pressure = p;
    ms.fire.cell = s_.cell;
    ms.fire.time_step = s_.time_step;
    ms.fire.max_strain_rate = s_.compression_rate;
    ms.force_tolerance = force_tolerance;
    ms.stress_tolerance = stress_tolerance;
    // The stages may hand on a stalled state; the polish's fallbacks run to
    // their tolerance (Newton has failed from where they start).
    if (polishes() && std::string_view(stage) == "enthalpy_fire") {
      ms.stall_window = kFireStallWindow;
      ms.stall_ceiling = kHandOverRatio;
    }
    const bool resumed = resume_ != nullptr && st_.fire_started && st_.stage == stage;
    const std::uint64_t start = resumed ? st_.fire.iteration : 0;
    const std::uint64_t spent_before = r_.steps - start;
    ms.max_iterations = start + budget_left();
    if (resumed) {
      ms.resume = &st_.fire;
      ms.resume_forces = &st_.fire_forces;
      ms.resume_stall = &st_.fire_stall;
    }
    ms.at_check = [&](const EnthalpyFireState& fire, const ForceSummary& f, const FireStall& stall) {
      r_.steps = spent_before + fire.iteration;
      checkpoint_if_due(sink_, system_, [&] {
        st_.fire = fire;
        st_.fire_forces = f;
        st_.fire_stall = stall;
        st_.fire_started = true;
        return progress(stage);
      });
    };
    // Points on a fixed iteration grid, so that a resumed run records the same ones.
    const EnthalpyMinimizationResult mr = minimize_enthalpy(system_, ms, [&](std::uint64_t iteration, const PackingMeasures& m) {
      if (iteration % kFireRecordEvery == 0) record(m, "fire");
    });
    r_.steps = spent_before + mr.iterations;
    st_.fire_started = false;
    record(system_, "fire");
    if (mr.stalled) ++r_.fire_stalls;
    return mr.converged || mr.stalled || fail(mr.diagnosis);
  }

  // Newton polish at pressure p, with FIRE wherever the matrix is
  // indefinite or Newton stalls (newton_with_fire_fallback); checkpoints at
  // the Newton attempts' safe points (stage "newton", extra state
  // "within_floor" where the polish holds one) and inside the FIRE runs.
  bool polish_at(double p) {
    NewtonSettings ns;
    ns.target_pressure = p;
    ns.cell = s_.cell;
    ns.force_tolerance = s_.force_tolerance;
    ns.pressure_tolerance = s_.pressure_tolerance;
    const bool resumed = resume_ != nullptr && (st_.stage == "newton" || st_.stage == "polish_fire");
    const auto within = resumed ? resume_->extras.find("within_floor") : decltype(resume_->extras.end()){};
    const System* resumed_within_floor = resumed && within != resume_->extras.end() ? &within->second : nullptr;
    const PolishOutcome po = newton_with_fire_fallback(
        system_, ns, s_.fire_force_tolerance,
        [&](double tolerance, const NewtonResult* last, const PolishProgress& progress) {
          if (last) r_.round_off_floor = last->at_floor ? last->floor : 0.0;
          st_.polish = progress;
          return fire_to(p, tolerance, std::max(s_.fire_stress_tolerance, s_.pressure_tolerance), "polish_fire");
        },
        [&](const NewtonIteration& it) {
          ++r_.newton_iterations;
          r_.newton_solves += static_cast<std::uint64_t>(it.solves);
          r_.newton_solver = linear_solver_name(it.solver);
          r_.newton_factor_bytes = std::max(r_.newton_factor_bytes, it.factor_bytes);
          record(system_, "newton");
        },
        [&](const System& state, const PolishProgress& progress, const System* within_floor) {
          ExtraStates extras;
          if (within_floor) extras.emplace_back("within_floor", within_floor);
          checkpoint_if_due(sink_, state, [&] {
            st_.polish = progress;
            return this->progress("newton");
          }, extras);
        },
        resumed ? &st_.polish : nullptr, resumed_within_floor);
    r_.round_off_floor = po.last.at_floor ? po.last.floor : 0.0;
    if (po.converged) return true;
    return !po.fire_failed && fail(po.diagnosis);
  }

  // The enthalpy path (see the header). Frictionless: FIRE at the quench
  // pressure p_q (from the gas), then at p_q / 10, p_q / 100, ... to a
  // coarse tolerance, then at p_t, then the Newton polish. Frictional: FIRE
  // at p_t. Each FIRE stage takes checkpoints (`fire_stage`).
  bool minimise_enthalpy() {
    const std::vector<double> pressures = fire_stage_pressures();
    const bool resumed = st_.stage == "enthalpy_fire" && resume_ != nullptr;
    const bool in_polish = resume_ != nullptr && (st_.stage == "newton" || st_.stage == "polish_fire");
    for (std::size_t k = in_polish ? pressures.size() : resumed ? st_.fire_stage : 0; k < pressures.size(); ++k) {
      st_.fire_stage = k;
      const bool last = k + 1 == pressures.size();
      const double force = k == 0 && !last ? kQuenchTolerance
                           : !last         ? kDecompressionTolerance
                           : polishes()    ? s_.fire_force_tolerance
                                           : s_.force_tolerance;
      const double stress = k == 0 && !last ? kQuenchStressTolerance
                            : !last         ? kDecompressionStressTolerance
                            : polishes() ? std::max(s_.fire_stress_tolerance, s_.pressure_tolerance)
                                         : s_.pressure_tolerance;
      if (!fire_to(pressures[k], force, stress, "enthalpy_fire")) return false;
    }
    return !polishes() || polish_at(s_.target_pressure);
  }

  // p_q, p_q / kDecompression, ... while above kDecompression^(1/2) p_t,
  // then p_t (frictional: p_t only).
  std::vector<double> fire_stage_pressures() const {
    std::vector<double> p;
    if (polishes())
      for (double q = quench_pressure(); q > std::sqrt(kDecompression) * s_.target_pressure; q /= kDecompression)
        p.push_back(q);
    p.push_back(s_.target_pressure);
    return p;
  }

  // The pressure at which the mean-field estimate puts the mean half overlap
  // at kQuenchOverlap R (protocol/jamming_estimate.h).
  double quench_pressure() const {
    const double R = 0.5 * (system_.particles().min_radius() + system_.particles().max_radius());
    return jammed_pressure(system_.law(), R, kQuenchOverlap * R, dim_);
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

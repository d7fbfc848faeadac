#include "dynamics/step_monitor.h"

#include <fmt/format.h>
#include <signal.h>

#include <cmath>

#include "contact/pair_kernel.h"
#include "dynamics/time_step.h"

namespace granpack {

namespace {

StepMonitor*& active() {
  static StepMonitor* monitor = nullptr;
  return monitor;
}

bool finite(const Vec3& v) { return v.allFinite(); }

// The first grain with a non-finite position, velocity, spin or force (npos: none).
std::size_t first_nonfinite_grain(const Particles& p, const char** what) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::pair<const char*, const Vec3*> fields[] = {{"position", &p.position[i]}, {"velocity", &p.velocity[i]},
                                                          {"angular velocity", &p.omega[i]}, {"force", &p.force[i]},
                                                          {"torque", &p.torque[i]}};
    for (const auto& [name, v] : fields)
      if (!finite(*v)) {
        *what = name;
        return i;
      }
  }
  return static_cast<std::size_t>(-1);
}

struct WorstContact {
  std::uint32_t i = 0, j = 0;
  double ratio = 0.0;  // half overlap / min radius (inf: non-finite geometry)
  bool found() const { return ratio > 0.0; }
};

// The listed pair with the largest half overlap relative to the smaller
// radius, or the first with a non-finite one.
WorstContact worst_contact(const System& s) {
  const PairList& pl = s.neighbors().pairs();
  const auto& x = s.particles().position;
  const auto& R = s.particles().radius;
  WorstContact w;
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p) {
      const std::uint32_t j = pl.partner[p];
      const Vec3 d = x[j] - x[i] + s.cell().image_shift(unpack_image(pl.image[p]));
      const double xi = half_overlap(R[i], R[j], d.norm());
      if (!std::isfinite(xi)) return {i, j, INFINITY};
      if (xi / std::min(R[i], R[j]) > w.ratio) w = {i, j, xi / std::min(R[i], R[j])};
    }
  return w;
}

}  // namespace

StepMonitor::StepMonitor(const BlowUpLimits& limits) : limits_(limits) {
  if (!(limits.max_overlap_ratio > 0.0))
    throw InputError(fmt::format("largest overlap {}: must be > 0 (a fraction of the smaller radius)", limits.max_overlap_ratio));
  if (limits.check_interval == 0) throw InputError("blow-up check interval must be >= 1 step");
  if (!(limits.energy_growth > 1.0)) throw InputError(fmt::format("energy growth factor {}: must be > 1", limits.energy_growth));
}

void StepMonitor::after_newton_solve() {
  if (++steps_seen_ == limits_.kill_at_step) ::raise(SIGKILL);
}

void StepMonitor::after_step(const System& system, const ForceSummary& forces, double dt) {
  dt_ = dt;
  if (++steps_seen_ == limits_.kill_at_step) ::raise(SIGKILL);
  if (!std::isfinite(forces.stress.trace())) fail(system, "a contact force is not finite (NaN or inf in the stress)");
  if (!(forces.max_overlap_ratio <= limits_.max_overlap_ratio))
    fail(system, fmt::format("a half overlap reached {:.3g} of the smaller radius (limit {:.3g})",
                             forces.max_overlap_ratio, limits_.max_overlap_ratio),
         true);
  if (std::isfinite(forces.max_contact_frequency2))
    max_good_frequency2_ = std::max(max_good_frequency2_, forces.max_contact_frequency2);
  if (system.step % limits_.check_interval == 0) full_check(system, true);
}

void StepMonitor::check_state(const System& system) { full_check(system, false); }

// scheduled: a check on the step grid, which compares the energy with the
// previous scheduled check and becomes the next one's baseline.
void StepMonitor::full_check(const System& system, bool scheduled) {
  const char* what = "";
  if (const std::size_t i = first_nonfinite_grain(system.particles(), &what); i != static_cast<std::size_t>(-1))
    fail(system, fmt::format("grain id {} (index {}) has a non-finite {}", system.particles().id[i], i, what));
  const double energy = system.kinetic_energy() + system.elastic_energy();
  if (!std::isfinite(energy)) fail(system, "the kinetic + elastic energy is not finite");
  if (!scheduled) return;
  // Compare only consecutive checks of the same trajectory (a protocol may
  // continue from a copy) with the cell unchanged in between (no drive).
  const bool consecutive = have_energy_ && system.step == last_check_step_ + limits_.check_interval;
  const bool undriven = system.cell().matrix() == last_cell_;
  if (consecutive && undriven && energy > limits_.energy_growth * last_energy_ && energy > 1e-9 * max_energy_)
    fail(system, fmt::format("the kinetic + elastic energy grew from {:.4g} J to {:.4g} J between steps {} and {} "
                             "with the cell fixed (no drive): the dynamics is unstable",
                             last_energy_, energy, last_check_step_, system.step));
  have_energy_ = true;
  last_energy_ = energy;
  max_energy_ = std::max(max_energy_, energy);
  last_check_step_ = system.step;
  last_cell_ = system.cell().matrix();
}

void StepMonitor::fail(const System& system, const std::string& what, bool overlap) const {
  const Particles& p = system.particles();
  std::string grain, contact;
  const char* field = "";
  if (const std::size_t i = first_nonfinite_grain(p, &field); i != static_cast<std::size_t>(-1))
    grain = fmt::format("; first bad grain: id {} (index {}), non-finite {}", p.id[i], i, field);
  const WorstContact w = worst_contact(system);
  if (w.found())
    contact = fmt::format("; worst contact: grains id {} and id {} (indices {}, {}), half overlap {:.3g} of the smaller radius",
                          p.id[w.i], p.id[w.j], w.i, w.j, w.ratio);
  std::string advice;
  if (max_good_frequency2_ > 0.0) {
    ForceSummary stiffest;
    stiffest.max_contact_frequency2 = max_good_frequency2_;
    const TimeStepCheck c = check_time_step(dt_, stiffest);
    advice = fmt::format("; dt = {:.4g} s: the stiffest contact of the good steps had dt*omega = {:.3g}, a safe dt is <= {:.4g} s "
                         "(dt*omega <= {}, dynamics/time_step.h)",
                         dt_, c.dt_omega, c.safe_dt, kMaxStepTimesFrequency);
    // At a stable step the overlap grew under the load itself: a smaller
    // step cannot help (dt omega < 2 is velocity Verlet's stability edge).
    if (overlap && c.dt_omega < kStableStepTimesFrequency)
      advice += fmt::format("; the step was stable (dt*omega < {}): the load is too high for the model, whose Hertz "
                            "contacts do not hold at such overlaps; lower the pressure (docs/preparation.md \"Pressures\")",
                            kStableStepTimesFrequency);
  } else {
    advice = fmt::format("; dt = {:.4g} s (no contact was seen before the failure to estimate a safe dt)", dt_);
  }
  throw BlowUpError(fmt::format("blow-up at step {}: {}{}{}{}", system.step, what, grain, contact, advice));
}

StepMonitor* active_step_monitor() { return active(); }

ScopedStepMonitor::ScopedStepMonitor(StepMonitor& monitor) : previous_(active()) { active() = &monitor; }
ScopedStepMonitor::~ScopedStepMonitor() { active() = previous_; }

}  // namespace granpack

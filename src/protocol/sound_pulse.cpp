#include "protocol/sound_pulse.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "measure/contacts.h"
#include "measure/coordination.h"

namespace granpack {

const char* to_string(Polarisation p) { return p == Polarisation::longitudinal ? "longitudinal" : "transverse"; }

void PulseSettings::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) throw InputError(fmt::format("pulse {} = {}: must be a finite number > 0", name, v));
  };
  positive(strain, "strain");
  if (strain >= 1e-2) throw InputError(fmt::format("pulse strain = {}: must be < 1e-2 (a sound wave, not a shock)", strain));
  positive(speed, "speed");
  positive(wavelength, "wavelength");
  positive(slab, "slab thickness");
  positive(time_step, "time step");
  if (planes < 4) throw InputError(fmt::format("pulse planes = {}: must be >= 4 (speeds are fitted over the planes)", planes));
  if (samples_per_period < 8)
    throw InputError(fmt::format("pulse samples per period = {}: must be >= 8", samples_per_period));
  if (planes_recorded < 0 || planes_recorded > planes)
    throw InputError(fmt::format("pulse planes recorded = {}: must lie in [0, {}]", planes_recorded, planes));
}

PulseGeometry pulse_geometry(const System& packing, const PulseSettings& s) {
  s.validate();
  const Cell& cell = packing.cell();
  PulseGeometry g;
  g.length = cell.perpendicular_width(0);
  g.direction = cell.inverse().row(0).transpose().normalized();
  g.polarisation = s.polarisation == Polarisation::longitudinal ? g.direction : Vec3(cell.matrix().col(1).normalized());
  const double first = std::max(0.5 * s.wavelength, s.slab), last = 0.5 * g.length - 1.25 * s.wavelength;
  if (!(last - first >= 2.0 * s.wavelength)) {
    // Advice that works for this packing: the same cross-section, long
    // enough (side ratios A,1,1 with A the length over the width, and the
    // grains in proportion to the length).
    const int d = packing.dim();
    const double needed = 2.0 * (first + 3.25 * s.wavelength);
    const double aspect = std::ceil(needed / cell.perpendicular_width(1));
    const double grains = std::ceil(static_cast<double>(packing.size()) * needed / g.length);
    throw InputError(fmt::format(
        "sample too short for the pulse: length {:.4g} m along the propagation holds the planes between {:.4g} m and "
        "{:.4g} m from the source, which must span at least two wavelengths ({:.4g} m); the length must be at least "
        "{:.4g} m: prepare it with --N {:g} --aspect {:g},{} (this cross-section, long enough), or choose a shorter "
        "wavelength",
        g.length, first, std::max(last, first), 2.0 * s.wavelength, needed, grains, aspect, d == 3 ? "1,1" : "1"));
  }
  for (int k = 0; k < s.planes; ++k) g.distance.push_back(first + (last - first) * k / (s.planes - 1));
  return g;
}

double PulsePlan::displacement(double t) const {
  return t >= period ? 0.0 : displacement_amplitude * 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * t / period));
}

System pulse_start(const System& packing) {
  System sys = packing;
  sys.set_sort_interval(0);
  Particles& p = sys.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i].setZero();
    p.omega[i].setZero();
  }
  prime_forces(sys);
  return sys;
}

PulsePlan plan_pulse(const System& sys, const PulseSettings& s, int sign) {
  if (sign < -1 || sign > 1) throw InputError("pulse sign must be +1, -1 or 0");
  PulsePlan plan;
  plan.geometry = pulse_geometry(sys, s);
  const PulseGeometry& g = plan.geometry;
  plan.period = s.wavelength / s.speed;
  plan.displacement_amplitude = sign * s.strain * s.speed * plan.period / std::numbers::pi;
  plan.time_step = s.time_step;

  // Slabs: the source, and each plane's two (at +x and -x), network grains only.
  const Particles& p = sys.particles();
  const std::vector<ContactRecord> records = contact_records(sys);
  const Coordination coord = coordination(p.size(), sys.dim(), sys.law().has_tangential(), records);
  plan.planes.resize(g.distance.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    double r = sys.cell().reduced(p.position[i])(0);
    r -= std::floor(r + 0.5);  // in [-1/2, 1/2)
    const double x = std::abs(r) * g.length;
    if (x < 0.5 * s.slab) {
      plan.source.push_back(i);
      continue;
    }
    if (coord.is_rattler[i]) continue;
    for (std::size_t k = 0; k < g.distance.size(); ++k)
      if (std::abs(x - g.distance[k]) < 0.5 * s.slab) plan.planes[k].push_back(i);
  }
  for (std::size_t k = 0; k < plan.planes.size(); ++k)
    if (plan.planes[k].empty())
      throw InputError(fmt::format("pulse: the recording plane at {:.4g} m holds no network grain (slab {:.4g} m)",
                                   g.distance[k], s.slab));
  if (plan.source.empty()) throw InputError(fmt::format("pulse: the source slab ({:.4g} m) holds no grain", s.slab));

  const int last_plane = s.planes_recorded > 0 ? s.planes_recorded : s.planes;
  const double duration = g.distance[static_cast<std::size_t>(last_plane - 1)] / s.speed + 2.0 * plan.period;
  plan.steps = static_cast<std::uint64_t>(std::ceil(duration / s.time_step));
  plan.stride = static_cast<std::uint64_t>(std::max(1.0, std::floor(plan.period / (s.samples_per_period * s.time_step))));
  return plan;
}

PulseRecord pulse_record(const PulsePlan& plan, Eigen::MatrixXd signal, double seconds) {
  PulseRecord rec;
  rec.geometry = plan.geometry;
  rec.period = plan.period;
  rec.displacement_amplitude = plan.displacement_amplitude;
  for (Eigen::Index a = 0; a < signal.rows(); ++a)
    rec.time.push_back(static_cast<double>(static_cast<std::uint64_t>(a) * plan.stride) * plan.time_step);
  rec.signal = std::move(signal);
  for (const auto& plane : plan.planes) rec.plane_grains.push_back(plane.size());
  rec.source_grains = plan.source.size();
  rec.steps = plan.steps;
  rec.seconds = seconds;
  return rec;
}

PulseRecord run_pulse(const System& packing, const PulseSettings& s, int sign, const std::function<void(double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  System sys = pulse_start(packing);
  const PulsePlan plan = plan_pulse(sys, s, sign);
  const PulseGeometry& g = plan.geometry;
  const Particles& p = sys.particles();
  const std::vector<Vec3> start = p.position;
  DrivenGrains source;
  source.grains = plan.source;

  const double dt = plan.time_step;
  std::vector<std::vector<double>> samples;
  auto sample = [&] {
    std::vector<double> row(plan.planes.size());
    for (std::size_t k = 0; k < plan.planes.size(); ++k) {
      double sum = 0.0;
      for (std::size_t i : plan.planes[k]) sum += sys.cell().minimum_image(p.position[i] - start[i]).dot(g.polarisation);
      row[k] = sum / static_cast<double>(plan.planes[k].size());
    }
    samples.push_back(std::move(row));
  };
  sample();
  const std::uint64_t report_every = std::max<std::uint64_t>(1, plan.steps / 50);
  for (std::uint64_t step = 0; step < plan.steps;) {
    const double t = static_cast<double>(step) * dt;
    source.velocity = (plan.displacement(t + dt) - plan.displacement(t)) / dt * g.polarisation;
    velocity_verlet_step(sys, dt, Mat3::Zero(), GlobalDamping{}, source);
    ++step;
    if (step % plan.stride == 0) sample();
    if (progress && step % report_every == 0) progress(static_cast<double>(step) / static_cast<double>(plan.steps));
  }
  Eigen::MatrixXd signal(static_cast<Eigen::Index>(samples.size()), static_cast<Eigen::Index>(plan.planes.size()));
  for (std::size_t a = 0; a < samples.size(); ++a)
    for (std::size_t k = 0; k < plan.planes.size(); ++k)
      signal(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(k)) = samples[a][k];
  return pulse_record(plan, std::move(signal), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}

}  // namespace granpack

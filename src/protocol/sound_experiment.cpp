#include "protocol/sound_experiment.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "measure/contacts.h"
#include "measure/packing_fraction.h"
#include "protocol/relaxation.h"
#include "protocol/relaxation_schedule.h"
#include "response/vibrational_modes.h"

namespace granpack {

namespace {

// Background above this fraction of a pulse's signal is subtracted.
constexpr double kBackgroundLimit = 1e-3;

// The pulse of one polarisation; speed and time step 1 where only the geometry is wanted.
PulseSettings pulse_settings(const SoundSettings& s, double diameter, Polarisation pol, double speed = 1.0,
                             double time_step = 1.0) {
  PulseSettings ps;
  ps.polarisation = pol;
  ps.speed = speed;
  ps.wavelength = s.wavelength_diameters * diameter;
  ps.slab = s.slab_diameters * diameter;
  ps.planes = s.planes;
  ps.time_step = time_step;
  ps.samples_per_period = s.samples_per_period;
  return ps;
}

SoundSpeeds speeds_of(const Moduli& m, int dim, double rho) {
  const double M = m.bulk + (dim == 3 ? 4.0 / 3.0 : 1.0) * m.shear;
  return {std::sqrt(M / rho), std::sqrt(m.shear / rho)};
}

}  // namespace

SoundExperiment sound_experiment(const System& given, const SoundSettings& s,
                                 const std::function<void(const std::string&, double)>& progress,
                                 PulseEngine* given_engine) {
  BuiltInPulseEngine built_in;
  PulseEngine& engine = given_engine ? *given_engine : built_in;
  System packing = s.alpha ? moduli_state(given, ModuliLaw{.alpha = *s.alpha, .friction = s.friction.value_or(kModuliFriction)})
                           : given;
  if (!s.alpha && packing.law().has_tangential() && s.friction) {
    ContactLaw law = packing.law();
    law.friction = *s.friction;
    packing.set_law(law);
  }
  engine.check(packing);  // before the settling, to refuse early
  const auto t0 = std::chrono::steady_clock::now();
  const double diameter = 2.0 * packing.particles().mean_radius();
  SoundExperiment out;
  out.engine = engine.name();
  out.friction = packing.law().friction;
  out.tangential = packing.law().has_tangential();
  out.highest_frequency_bound =
      std::sqrt(highest_frequency_squared_bound(packing, packing.law().has_tangential() ? packing.law().alpha : 0.0));
  out.time_step = s.time_step > 0.0 ? s.time_step : kRelaxationStepTimesFrequency / out.highest_frequency_bound;
  out.balance_before = current_balance(packing);
  if (packing.law().has_tangential()) {
    // A frictional packing at its preparation tolerance still creeps (soft
    // rolling modes): settle it at fixed cell, nothing sliding, so that the
    // pulse starts from rest.
    StrainStepSettings settling;
    settling.time_step = out.time_step;
    settling.damping = default_moduli_damping(packing.law().alpha, out.time_step);
    settling.max_steps = s.max_settle_steps;
    if (progress) progress("settling", 0.0);
    out.settled = settle(packing, settling, s.settle_tolerance, &out.settle_steps);
  }
  out.balance_after = current_balance(packing);
  engine.check(packing);  // the settled state, before the linear response's cost
  // A sample too short is refused before anything runs.
  const PulseGeometry geometry = pulse_geometry(packing, pulse_settings(s, diameter, Polarisation::transverse));
  LinearResponseOptions lro;
  lro.keep_relaxation = true;  // for its map of the network's grains
  // The prediction with the springs the pulse runs on: a packing held by
  // friction keeps its own (without --alpha).
  if (!s.alpha && held_by_friction(packing)) lro.springs = Springs::own;
  out.response = linear_response(packing, lro);
  if (!out.response.ok()) throw InputError(fmt::format("sound: the packing has no linear response: {}", out.response.message));
  const int dim = packing.dim();
  const double volume = packing.cell().volume();
  // The network's grains: those the linear response keeps (its rattler rule).
  double network_mass = 0.0, mass = 0.0;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    mass += packing.particles().mass[i];
    if (out.response.relaxation_dofs.active[i]) network_mass += packing.particles().mass[i];
  }
  // 2D: the grains' mass per area (their moduli are per length, N/m).
  out.rho = dim == 3 ? packing_fraction(packing) * s.grain_density : mass / volume;
  out.rho_network = network_mass / volume;
  if (out.response.B_moduli.shear <= 0.0 || out.response.B_moduli.bulk <= 0.0)
    throw InputError(fmt::format("sound: the packing's moduli are not positive (K {:.4g}, mu {:.4g}): it carries no sound",
                                 out.response.B_moduli.bulk, out.response.B_moduli.shear));
  out.predicted = speeds_of(out.response.B_moduli, dim, out.rho);
  out.predicted_network = speeds_of(out.response.B_moduli, dim, out.rho_network);
  {
    const Mat3 gamma = acoustic_tensor(out.response.B, dim, geometry.direction);
    const Vec3 &n = geometry.direction, &t = geometry.polarisation;
    const double along = n.dot(gamma * n), across = t.dot(gamma * t);
    if (!(along > 0.0 && across > 0.0))
      throw InputError(fmt::format("sound: the packing's acoustic tensor along the pulse is not positive (u.Gamma.u = {:.4g} "
                                   "longitudinal, {:.4g} transverse)",
                                   along, across));
    out.predicted_along = {std::sqrt(along / out.rho_network), std::sqrt(across / out.rho_network)};
  }

  std::vector<double> strains = s.strains;
  std::sort(strains.begin(), strains.end());
  for (Polarisation pol : s.polarisations) {
    PulseSettings ps = pulse_settings(s, diameter, pol,
                                      pol == Polarisation::longitudinal ? out.predicted_along.longitudinal
                                                                        : out.predicted_along.transverse,
                                      out.time_step);
    std::optional<PulseRecord> background_short, background_full;
    for (double strain : strains) {
      ps.strain = strain;
      const std::string what = fmt::format("{} {:.3g}", to_string(pol), strain);
      auto report = [&](const char* stage) {
        return [&, stage](double f) {
          if (progress) progress(fmt::format("{} {}", what, stage), f);
        };
      };
      PulseSettings check = ps;
      check.planes_recorded = s.check_planes;
      if (!background_short) background_short = engine.run(packing, check, 0, report("background"));
      const PulseRecord plus = engine.run(packing, check, 1, report("linearity +"));
      const PulseRecord minus = engine.run(packing, check, -1, report("linearity -"));
      PulseMeasurement m;
      m.polarisation = pol;
      m.strain = strain;
      const auto planes = static_cast<std::size_t>(s.check_planes);
      m.background_ratio = background_ratio(plus, *background_short, planes);
      m.background_subtracted = m.background_ratio > kBackgroundLimit;
      m.linearity_error = linearity_error(plus, minus, m.background_subtracted ? &*background_short : nullptr, planes);
      m.linear = m.linearity_error <= s.window_tolerance;
      if (!m.linear && strain == strains.front())
        throw InputError(fmt::format(
            "the pulse strain {:.3g} lies outside the linear window ({}): the pulses of +strain and -strain differ by "
            "{:.3g} of their peak on the first {} planes (limit {:.3g}){}; choose a smaller amplitude",
            strain, to_string(pol), m.linearity_error, s.check_planes, s.window_tolerance,
            m.background_subtracted ? fmt::format(", after subtracting the packing's own motion ({:.3g} of the signal)",
                                                  m.background_ratio)
                                    : ""));
      m.record = engine.run(packing, ps, 1, report("pulse"));
      if (m.background_subtracted) {
        if (!background_full) background_full = engine.run(packing, ps, 0, report("background, full"));
        m.record = subtract_background(std::move(m.record), *background_full);
      }
      m.arrivals = arrivals(m.record);
      m.dispersion = dispersion(m.record);
      out.pulses.push_back(std::move(m));
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack

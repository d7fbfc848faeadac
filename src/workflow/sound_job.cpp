#include "workflow/sound_job.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "protocol/lammps_pulse.h"
#include "workflow/option_names.h"

namespace granpack {

using json = nlohmann::json;

namespace {

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

std::vector<Polarisation> polarisations(const std::string& name) {
  if (name == "both") return {Polarisation::longitudinal, Polarisation::transverse};
  if (name == "longitudinal") return {Polarisation::longitudinal};
  if (name == "transverse") return {Polarisation::transverse};
  throw InputError(fmt::format("{}: must be 'longitudinal', 'transverse' or 'both'",
                               option_value("polarisation", fmt::format("'{}'", name))));
}

}  // namespace

SoundSettings sound_settings(const SoundRequest& r, double grain_density) {
  SoundSettings s;
  s.polarisations = polarisations(r.polarisation);
  if (r.strains.empty()) throw InputError(option("strain") + ": give at least one amplitude");
  for (double e : r.strains)
    if (!(e > 0.0 && e < 1e-2)) throw InputError(fmt::format("{}: must lie in (0, 1e-2)", option_value("strain", e)));
  if (!(r.wavelength >= 2.0 && std::isfinite(r.wavelength)))
    throw InputError(fmt::format("{}: must be >= 2 grain diameters (a shorter pulse sees the grains, not a medium)",
                                 option_value("wavelength", r.wavelength)));
  if (!(r.slab > 0.0 && r.slab <= r.wavelength / 4.0))
    throw InputError(fmt::format("{}: must lie in (0, wavelength / 4 = {}] grain diameters", option_value("slab", r.slab),
                                 r.wavelength / 4.0));
  if (r.planes < 4 || r.planes > 1000) throw InputError(fmt::format("{}: must lie in [4, 1000]", option_value("planes", r.planes)));
  if (r.alpha && !(*r.alpha >= 0.0 && *r.alpha <= 1.0))
    throw InputError(fmt::format("{}: must lie in [0, 1]", option_value("alpha", *r.alpha)));
  if (r.pulse_friction && !(*r.pulse_friction > 0.0))
    throw InputError(fmt::format("{}: must be > 0 (or the packing's own)", option_value("pulse-friction", *r.pulse_friction)));
  if (!(grain_density > 0.0)) throw InputError(fmt::format("sound: grain density {} must be > 0", grain_density));
  s.strains = r.strains;
  s.wavelength_diameters = r.wavelength;
  s.slab_diameters = r.slab;
  s.planes = r.planes;
  s.check_planes = std::min(4, r.planes);
  s.alpha = r.alpha;
  s.friction = r.pulse_friction;
  s.grain_density = grain_density;
  return s;
}

std::unique_ptr<PulseEngine> pulse_engine(const SoundRequest& r, const std::filesystem::path& directory) {
  const SoundRequest defaults;
  if (r.engine == "granpack") {
    if (r.mpi != defaults.mpi || r.lammps != defaults.lammps || r.mpi_launcher != defaults.mpi_launcher)
      throw InputError(fmt::format("{}, {} and {} are for {}", option("mpi"), option("lammps"), option("mpi-launcher"),
                                   option_value("engine", "lammps")));
    return std::make_unique<BuiltInPulseEngine>();
  }
  if (r.engine != "lammps")
    throw InputError(fmt::format("{}: must be 'granpack' or 'lammps'", option_value("engine", fmt::format("'{}'", r.engine))));
  if (r.mpi < 1) throw InputError(fmt::format("{}: must be >= 1", option_value("mpi", r.mpi)));
  LammpsSettings settings;
  settings.executable = r.lammps;
  settings.ranks = r.mpi;
  settings.launcher = r.mpi_launcher;
  settings.directory = directory;
  try {
    return std::make_unique<LammpsPulseEngine>(settings);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} ({}, {}, {})", e.what(), option_value("lammps", r.lammps), option_value("mpi", r.mpi),
                                 option_value("mpi-launcher", r.mpi_launcher)));
  }
}

json pulse_json(const PulseMeasurement& m, const SoundExperiment& e) {
  const bool longitudinal = m.polarisation == Polarisation::longitudinal;
  const double v = longitudinal ? e.predicted.longitudinal : e.predicted.transverse;
  const double v_nr = longitudinal ? e.predicted_network.longitudinal : e.predicted_network.transverse;
  const double v_along = longitudinal ? e.predicted_along.longitudinal : e.predicted_along.transverse;
  json dispersion = json::array();
  for (const SpectralPoint& sp : m.dispersion)
    dispersion.push_back({{"frequency_Hz", sp.frequency}, {"phase_velocity_m_s", sp.phase_velocity},
                          {"attenuation_1_m", sp.attenuation}, {"Q", optional_json(sp.quality)}});
  const Arrivals& a = m.arrivals;
  return {{"polarisation", to_string(m.polarisation)},
          {"strain", m.strain},
          {"linear", m.linear},
          {"linearity_error", m.linearity_error},
          {"background_ratio", m.background_ratio},
          {"background_subtracted", m.background_subtracted},
          {"period_s", m.record.period},
          {"displacement_amplitude_m", m.record.displacement_amplitude},
          {"source_grains", m.record.source_grains},
          {"steps", m.record.steps},
          {"seconds", m.record.seconds},
          {"speed_peak_m_s", a.speed_peak},
          {"speed_first_break_m_s", a.speed_first_break},
          {"fit_rms_residual_s", {{"peak", a.fit_peak.rms_residual}, {"first_break", a.fit_first_break.rms_residual}}},
          {"predicted_along_m_s", v_along},
          {"predicted_isotropic_m_s", v},
          {"predicted_isotropic_network_m_s", v_nr},
          {"peak_over_predicted_along", a.speed_peak / v_along},
          {"peak_over_predicted_isotropic", a.speed_peak / v},
          {"attenuation_peak_1_m", a.attenuation_peak},
          {"dispersion", dispersion}};
}

json sound_json(const SoundExperiment& e, const SoundSettings& s, const System& packing, const PackingMeasures& measures) {
  const bool two_d = packing.dim() == 2;
  const Moduli& B = e.response.B_moduli;
  json j;
  j["dim"] = packing.dim();
  j["grains"] = packing.size();
  j["packing_fraction"] = measures.packing_fraction;
  j["sample_length_m"] = e.pulses.empty() ? 0.0 : e.pulses.front().record.geometry.length;
  j["wavelength_diameters"] = s.wavelength_diameters;
  j["time_step_s"] = e.time_step;
  j["alpha"] = e.response.alpha;
  j["law"] = s.alpha ? "strain steps (fresh springs alpha k_t, no sliding)" : "the packing's own";
  j["springs"] = to_string(e.response.springs);  // of the linear response: the pulse's
  j["pulse_friction"] = e.tangential ? json(e.friction) : json(nullptr);
  j["settle"] = {{"applied", e.tangential},
                       {"converged", e.settled},
                       {"steps", e.settle_steps},
                       {"tolerance", s.settle_tolerance},
                       {"force_ratio_before", e.balance_before.force},
                       {"torque_ratio_before", e.balance_before.torque},
                       {"force_ratio_after", e.balance_after.force},
                       {"torque_ratio_after", e.balance_after.torque}};
  j["highest_frequency_bound_rad_s"] = e.highest_frequency_bound;
  j["density"] = {{"rho", e.rho}, {"rho_network", e.rho_network}, {"units", two_d ? "kg/m^2" : "kg/m^3"}};
  j["linear_response"] = {{"K", B.bulk},
                                {"mu", B.shear},
                                {"v_p_m_s", e.predicted.longitudinal},
                                {"v_s_m_s", e.predicted.transverse},
                                {"v_p_network_m_s", e.predicted_network.longitudinal},
                                {"v_s_network_m_s", e.predicted_network.transverse},
                                {"v_p_along_m_s", e.predicted_along.longitudinal},
                                {"v_s_along_m_s", e.predicted_along.transverse},
                                {"units", two_d ? "N/m" : "Pa"}};
  j["linear_window"] = {{"tolerance", s.window_tolerance}, {"check_planes", s.check_planes}};
  json pulses = json::array();
  for (const PulseMeasurement& m : e.pulses) pulses.push_back(pulse_json(m, e));
  j["pulses"] = pulses;
  j["engine"] = e.engine;
  j["seconds"] = e.seconds;
  return j;
}

}  // namespace granpack

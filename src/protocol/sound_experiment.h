// The whole sound experiment on one packing (docs/sound.md): the speeds the
// packing's own linear response predicts, then, for each polarisation and
// amplitude, the linearity check and the pulse, and what its signals say.
//
//   predicted  from the relaxed stress–strain tensor B of the exact linear
//              response (response/linear_response.h):
//              isotropic: rho v_p^2 = K + 4 mu / 3 (3D) or K + mu (2D),
//              rho v_s^2 = mu, with rho = phi rho_g (all grains, the paper's
//              convention; 2D: the grains' mass per area) and with
//              rho_network = the network's mass / V (rattlers carry no sound);
//              along the pulse: rho_network v^2 = u.Gamma.u with Gamma the
//              acoustic tensor of B for the propagation direction and u the
//              driven polarisation (a finite sample is not isotropic: the
//              pulse measures its own direction);
//   time step  0.2 / omega_bound, omega_bound^2 the Gershgorin bound on the
//              packing's highest frequency (vibrational_modes.h): the fastest
//              mode turns by at most 0.2 rad per step (velocity Verlet is
//              stable below 2), the pulse's own frequencies by far less;
//   law        the packing's own, or with `alpha` the law of the paper's
//              strain steps (strain_step.h `moduli_state`: fresh springs of
//              stiffness alpha k_t, a large mu_f, grains at rest), so that
//              a frictionless packing carries pulses at alpha = 1 as its
//              moduli do;
//   friction   where the law has tangential forces, the pulse runs with the
//              Coulomb coefficient `friction` (default: large, as the strain
//              steps, protocol/strain_step.h): a prepared frictional packing
//              holds many contacts at |F_t| = mu_f F_n, which slide under any
//              increment of one sign and stick under the other, so at the
//              packing's own mu_f no amplitude is linear;
//   settle     a packing with tangential forces is first settled at fixed
//              cell (damped, strain_step.h `settle`) until its force and
//              torque ratios are below settle_tolerance: at its preparation
//              tolerance it still creeps along soft rolling modes;
//   prediction the linear response with the pulse's springs: fresh with
//              `alpha`; without it, a packing held by friction keeps its
//              own (linear_response.h Springs::own, sticking, as the pulse
//              at its large default mu_f);
//   background a short run with the source held still records the packing's
//              own motion (a frictional packing at its tolerance creeps);
//              where it exceeds 1e-3 of a pulse's signal, a full-length one
//              is run and every signal is taken less it;
//   linearity  a short pulse of +strain and one of -strain, compared on the
//              first planes (sound_analysis.h `linearity_error`): inside the
//              linear window when the error is <= window_tolerance (1 %);
//   pulse      the full pulse of +strain, its arrival times, speeds,
//              dispersion and attenuation;
//   engine     who integrates the pulses (sound_pulse.h PulseEngine):
//              granpack itself, or LAMMPS (protocol/lammps_pulse.h); the
//              rest is the same for both.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "protocol/sound_analysis.h"
#include "protocol/sound_pulse.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"
#include "response/linear_response.h"

namespace granpack {

struct SoundSettings {
  std::vector<Polarisation> polarisations{Polarisation::longitudinal, Polarisation::transverse};
  std::vector<double> strains{1e-7};  // amplitudes; the smallest must lie inside the linear window
  double wavelength_diameters = 10.0; // dominant wavelength in mean grain diameters
  double slab_diameters = 1.0;        // slab thickness in mean grain diameters
  int planes = 24;
  int check_planes = 4;               // planes the linearity check compares
  double window_tolerance = 0.01;
  // The strain steps' law with this alpha (above); none: the packing's own law.
  std::optional<double> alpha;
  // Coulomb coefficient during the pulse (tangential laws only); none: the packing's own.
  std::optional<double> friction = kModuliFriction;
  double settle_tolerance = 1e-8;
  std::uint64_t max_settle_steps = 2000000;
  double time_step = 0.0;             // [s]; 0: 0.2 / omega_bound (above)
  double grain_density = 0.0;         // rho_g [kg/m^3], for rho = phi rho_g
  int samples_per_period = 40;
};

struct SoundSpeeds {
  double longitudinal = 0.0, transverse = 0.0;  // [m/s]
};

struct PulseMeasurement {
  Polarisation polarisation = Polarisation::longitudinal;
  double strain = 0.0;
  double linearity_error = 0.0;
  bool linear = false;  // linearity_error <= window_tolerance
  double background_ratio = 0.0;     // max |s_0| / max |s_+ - s_0| on the first planes
  bool background_subtracted = false;
  PulseRecord record;
  Arrivals arrivals;
  std::vector<SpectralPoint> dispersion;
};

struct SoundExperiment {
  LinearResponse response;
  double rho = 0.0, rho_network = 0.0;       // [kg/m^3] (2D: kg/m^2)
  SoundSpeeds predicted, predicted_network;  // isotropic, with rho and rho_network
  SoundSpeeds predicted_along;               // along the pulse, rho_network
  double time_step = 0.0;                    // [s]
  double highest_frequency_bound = 0.0;      // omega_bound [rad/s]
  std::vector<PulseMeasurement> pulses;      // per polarisation, then per amplitude (ascending)
  double friction = 0.0;                     // the Coulomb coefficient the pulses ran with
  BalanceRatios balance_before, balance_after;  // force and torque ratios before and after settling
  bool tangential = false;                   // the pulse law has tangential forces (then friction and settling apply)
  bool settled = false;                      // settled below settle_tolerance (tangential laws)
  std::uint64_t settle_steps = 0;
  std::string engine;                        // PulseEngine::name of the one that ran the pulses
  double seconds = 0.0;
};

// progress(what, fraction of that pulse run) now and then. Throws
// InputError when the linear response fails (no rigid network), the sample
// is too short, the engine cannot run this packing's pulses, or the
// smallest amplitude lies outside the linear window. engine: none, granpack's own.
SoundExperiment sound_experiment(const System& packing, const SoundSettings& settings,
                                 const std::function<void(const std::string&, double)>& progress = {},
                                 PulseEngine* engine = nullptr);

}  // namespace granpack

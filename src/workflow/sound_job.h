// A pulse experiment (protocol/sound_experiment.h) as `granpack sound`
// runs it and granpack.sound returns it (docs/sound.md): the request,
// validated once, the experiment's settings it implies, and the summary's
// fields, each pulse's speeds beside the packing's linear response.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "measure/packing_measures.h"
#include "protocol/sound_experiment.h"

namespace granpack {

// What a pulse experiment is asked for. Names as on the command line
// (`granpack sound --help`).
struct SoundRequest {
  std::string polarisation = "both";  // longitudinal | transverse | both
  std::vector<double> strains{1e-7};  // peak strains; the smallest must lie inside the linear window
  double wavelength = 10.0;           // dominant wavelength [mean grain diameters]
  double slab = 1.0;                  // source and recording slabs [mean grain diameters]
  int planes = 24;
  std::optional<double> alpha;        // the strain steps' law with this alpha; none: the packing's own law
  std::optional<double> pulse_friction = kModuliFriction;  // Coulomb mu_f during the pulse; none: the packing's own
  std::string engine = "granpack";    // who runs the pulses: granpack | lammps (protocol/lammps_pulse.h)
  int mpi = 1;                        // lammps: MPI ranks (1: LAMMPS alone, no launcher)
  std::string lammps = "lmp";         // lammps: the executable
  std::string mpi_launcher = "mpirun";  // lammps: runs `<launcher> -n <mpi> <lammps>`
};

// The experiment's settings for a packing of grains of density rho_g
// (InputError naming the option for a value out of range).
SoundSettings sound_settings(const SoundRequest& request, double grain_density);

// The engine the request names, the LAMMPS one with its decks in
// `directory` (InputError naming the option for a bad value, or a program
// that is not there).
std::unique_ptr<PulseEngine> pulse_engine(const SoundRequest& request, const std::filesystem::path& directory);

// One pulse: arrivals, speeds, the linearity check, dispersion.
nlohmann::json pulse_json(const PulseMeasurement& m, const SoundExperiment& e);

// The whole experiment (without the input's name and verdict).
nlohmann::json sound_json(const SoundExperiment& e, const SoundSettings& s, const System& packing, const PackingMeasures& measures);

}  // namespace granpack

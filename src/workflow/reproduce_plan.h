// The plan of `granpack reproduce` (docs/reproduce.md): what each --scale
// simulates, and the stages that turn it into the paper's figures. A stage
// is a list of granpack (or python) invocations run as child processes;
// the jobs of the later stages are built from the files the earlier ones
// wrote (the moduli run on the packings the sweeps converged).
// Every job says which file marks it finished, so a rerun into the same
// DIR skips finished jobs (and whole stages, cmd_reproduce.cpp).
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace granpack {

// What one scale simulates. Pressures in Pa (3D) and N/m (2D).
struct ReproduceScale {
  std::string name;
  std::size_t N = 0, N_2d = 0, N_friction = 0, N_finite_size = 0;
  std::vector<double> pressures_Pa, pressures_2d_N_per_m, pressures_friction_Pa;  // friction empty: not run
  long long seeds = 1;
  std::vector<double> alphas;            // linear-response moduli of every packing
  std::vector<double> reference_alphas;  // ... and of the packings at the reference pressure (Fig. 7)
  std::vector<double> dynamic_alphas;  // the paper's strain steps on the 100 kPa packing (seed 1)
  double dynamic_strain = 1e-6;
  double dynamic_relative_tolerance = 1e-5;  // moduli --relative-tolerance of the strain steps
  int corrected_emt_curve_points = 25;       // pressures of the corrected-EMT curves
  double reference_pressure_Pa = 1e5;          // the paper's 100 kPa: Figs. 7, 8, 10, 11, 12
  double reference_pressure_2d_N_per_m = 20.0; // the 2D packing for the chains of Fig. 11c
  std::size_t N_uniaxial = 0;          // the frictional packing under uniaxial compression (Fig. 11a); 0: none
  double uniaxial_stress_Pa = 1e4;     // its sigma_zz, near jamming as in Fig. 11a
  // Sound pulses (docs/sound.md) through long frictionless packings at these
  // pressures, at alpha = 1 as the velocities figure; N_sound 0: none.
  std::size_t N_sound = 0;
  std::vector<double> sound_pressures_Pa;
  double sound_aspect = 24.0;                // the sample's length over its width
  double sound_wavelength_diameters = 10.0;  // in mean grain diameters
  std::string preparation =
      "enthalpy minimisation by FIRE 2.0 (granpack prepare --relaxer fire, docs/preparation.md): frictionless packings "
      "polished by Newton; frictional ones by FIRE over translations and spins";
  std::string note;                    // what this scale leaves out and why
};
// reproduce's record of the scale (DIR/plan.json, summary.json), a key per member.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ReproduceScale, name, N, N_2d, N_friction, N_finite_size, pressures_Pa,
                                   pressures_2d_N_per_m, pressures_friction_Pa, seeds, alphas, reference_alphas,
                                   dynamic_alphas, dynamic_strain, dynamic_relative_tolerance, corrected_emt_curve_points,
                                   reference_pressure_Pa, reference_pressure_2d_N_per_m, N_uniaxial, uniaxial_stress_Pa,
                                   N_sound, sound_pressures_Pa, sound_aspect, sound_wavelength_diameters, preparation, note)

// "tiny" (the test), "quick" (make demo), "paper" (the paper's N,
// docs/physics.md "What the paper reports"); InputError otherwise.
ReproduceScale reproduce_scale(const std::string& name);

struct StageJob {
  std::vector<std::string> arguments;  // argv[1...]
  std::filesystem::path log;           // stdout + stderr
  std::filesystem::path done;          // exists once the job finished (skip it then)
  // When set, the job's stdout is a JSON document (granpack theory): it is
  // checked and moved to `done` atomically when the job succeeds.
  bool stdout_is_result = false;
};

// The arguments that continue `job` where an interrupted reproduction left
// it: a sweep that started into its directory (sweep_options.json there)
// goes on with `sweep --resume DIR`, keeping its finished runs; a prepare or
// moduli run that left a checkpoint (DIR/checkpoint/) with `<command>
// --resume DIR`; any other job starts afresh (its own arguments).
std::vector<std::string> continuing_arguments(const StageJob& job);

struct Stage {
  std::string id, title;
  bool python = false;   // run by the figures interpreter instead of granpack
  bool parallel = true;  // jobs share the cores (each OMP_NUM_THREADS=1); false: one job, all cores
  // Work done in this process when the stage starts, before its jobs are
  // built (the figures' seed tables, workflow/seed_tables.h); unset: none.
  std::function<void(const std::filesystem::path& dir)> before;
  // Builds the jobs from the run directory (called when the stage starts).
  std::function<std::vector<StageJob>(const std::filesystem::path& dir)> jobs;
  // Sweeps: (prepare runs finished, runs) from the sweep's folder, for the
  // progress line; unset for the others (their jobs are counted).
  std::function<std::pair<std::size_t, std::size_t>(const std::filesystem::path& dir)> sub_progress;
  // Why the stage cannot run here (empty: it can). Such a stage is
  // recorded as unavailable and tried again by the next rerun.
  std::function<std::string()> unavailable;
};

// The stages of a scale, in order. `has_analyze`: whether this granpack
// has the analyze command (Figs. 10 and 11); `python`: the figures
// interpreter, `script`: python/figures.py.
std::vector<Stage> reproduce_stages(const ReproduceScale& s, bool has_analyze, const std::string& python,
                                    const std::filesystem::path& script);

}  // namespace granpack

// Sound pulses run on LAMMPS (docs/sound.md "Pulses on LAMMPS"): the same
// pulse as run_pulse (sound_pulse.h, the same PulsePlan: slabs, source
// motion, sampling), integrated by Debian's LAMMPS, on one process or with
// domain decomposition under MPI. For each pulse the engine writes, in its
// own folder under `directory`,
//   packing.data  the packing at rest (io/lammps_data.h) with the source
//                 grains as type 2 and each grain's recording planes as the
//                 integer columns i_plane1 .. i_planeM (0: none; M > 1 only
//                 where the slabs of neighbouring planes overlap);
//   in.pulse      the deck: pair granular with the packing's law, fix move
//                 for the source (u(t) of the plan), nve/sphere for the
//                 rest, and per plane the mean displacement along the
//                 polarisation of its grains (compute displace/atom,
//                 chunk/atom, fix ave/chunk into signals_M.txt);
// runs `lmp` (or `<launcher> -n ranks lmp`), and reads the signals back.
//
// The law: Hertz (pair granular hertz/material with E / (1 - nu^2) =
// k_n / 2, the same force as docs/validation.md's mapping), and either no
// tangential force (tangential linear_nohistory 0 0) or Mindlin springs
// (mindlin/force with k_t = alpha k_t / 2 and mu_f). A LAMMPS data file
// carries no tangential history, so the springs start at zero: the engine
// runs frictionless packings, and fresh springs (sound --alpha) on
// packings whose springs are still at zero; it refuses springs that carry
// force, the microslip law, the power-law normal force and contact damping.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "protocol/sound_pulse.h"

namespace granpack {

struct LammpsSettings {
  std::string executable = "lmp";    // LAMMPS, a path or a name on PATH
  int ranks = 1;                     // MPI ranks; 1: LAMMPS runs alone, without the launcher
  // runs `<launcher> -n ranks <executable> ...`: a program and its own
  // options, split at spaces ("mpirun", "srun", "mpirun --oversubscribe")
  std::string launcher = "mpirun";
  std::filesystem::path directory;   // the pulses' folders
  void validate() const;             // InputError naming the setting (a program not found among them)
};

class LammpsPulseEngine final : public PulseEngine {
 public:
  explicit LammpsPulseEngine(LammpsSettings settings);
  const char* name() const override { return "lammps"; }
  void check(const System& packing) const override;
  PulseRecord run(const System& packing, const PulseSettings& settings, int sign,
                  const std::function<void(double)>& progress) override;

 private:
  LammpsSettings settings_;
  std::filesystem::path executable_, launcher_;
  std::vector<std::string> launcher_options_;
  int runs_ = 0;  // numbers the pulses' folders
};

}  // namespace granpack

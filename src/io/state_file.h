// packing.h5: the complete state of a run (docs/cli.md "Files"), readable with
// h5py. Reading it back and continuing gives the same trajectory bit for
// bit, because it holds everything the next step depends on:
//   /            attrs format="granpack-state", format_version, program_version,
//                dim, step, time [s], time_step [s], neighbor_builds, skin [m],
//                rng (engine state), config (TOML text), protocol (JSON text)
//   /material    attrs shear_modulus [Pa], poisson, density [kg/m^3]
//   /contact_law attrs k_n, k_t [Pa], normal ("hertz"|"power"), normal_coefficient,
//                normal_exponent, tangential ("none"|"mindlin"), alpha, friction,
//                beta_n, beta_t [N s/m], brilliantov_A [s]
//   /cell        H (3x3, cell vectors as columns) [m]; reference_H, the cell
//                at the last neighbour-list build
//   /particles   id, radius [m], mass [kg], inertia [kg m^2], position [m],
//                velocity (peculiar) [m/s], omega [1/s], force [N], torque [N m]
//                (of the last evaluation, which the next half kick uses), and
//                reference_reduced (positions at the last list build)
//   /contacts    i, j (grain indices, i < j), tangential_force (on grain i) [N]
#pragma once

#include <filesystem>
#include <string>

#include "core/material.h"
#include "dynamics/system.h"

namespace granpack::io {

inline constexpr int kStateFormatVersion = 1;

// What a run stores beside the System.
struct RunRecord {
  Material material;
  double time_step = 0.0;  // [s]; 0 when no dynamics has run
  std::string rng;         // Random::serialize(); empty if no generator
  std::string config;      // TOML text the run was started with
  std::string protocol;    // JSON text: protocol name, parameters, stage
};

// Atomic: a crash never leaves a partial packing.h5.
void write_state_file(const std::filesystem::path& path, const System& system, const RunRecord& record);

struct LoadedState {
  System system;
  RunRecord record;
};

// Throws InputError naming the file and the missing or malformed object.
LoadedState read_state_file(const std::filesystem::path& path);

// True when the file starts with the HDF5 signature (to tell it from a dump).
bool is_hdf5_file(const std::filesystem::path& path);

}  // namespace granpack::io

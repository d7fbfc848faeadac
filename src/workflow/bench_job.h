// `granpack bench` (docs/performance.md): particle-steps per second of the
// damped Hertz–Mindlin dynamics on a dense packing, with each requested
// thread count. The generated packing is glass, bidisperse, compressed
// frictionless to about 1 MPa (phi about 0.64), then given tangential
// springs (Hertz–Mindlin, unless the overrides switch them off); above
// kLargestCompressed grains it is a tiling of a compressed one (core/
// tiling.h). A given packing (packing.h5 or LAMMPS dump) is timed as it is.
// Every thread count starts from the same state, read back from a state
// file so that one System is held at a time; the final states are compared
// bit for bit (by digest).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/model_config.h"
#include "measure/packing_measures.h"

namespace granpack {

struct BenchRequest {
  std::string in;                   // time this packing; empty: generate one
  std::size_t N = 10000;            // grains of the generated packing
  std::optional<int> dim;           // unset: 3 for a generated packing, the file's own for --in
  std::optional<double> p;          // pressure of the generated packing [Pa] (2D: N/m); unset: the dimension's default
  std::uint64_t steps = 2000, seed = 1;
  std::vector<std::string> threads{"1", "2", "auto"};  // each a count or "auto" (the governor's choice)
  bool competing_load = false;      // time beside one other CPU-bound process
  std::string config;               // TOML model file (empty: glass)
  io::ModelOverrides overrides;     // --alpha, --friction-coefficient, --tangential, --time-step-factor
};

// The generated packing's default pressure: 1 MPa in 3D; in 2D the line
// pressure of 1 MPa on grains of 0.2 mm diameter, 200 N/m (10^6 N/m would
// crush the discs).
double default_bench_pressure(int dim);

struct BenchTiming {
  std::string threads;  // as requested
  double wall_s = 0.0, particle_steps_per_s = 0.0;
  std::uint64_t neighbor_builds = 0;
  int threads_at_end = 1;  // the count the step loops ran with at the end (1 below parallel_min_grains)
};

struct BenchResult {
  std::size_t N = 0;
  std::optional<int> dim;           // unset: 3 for a generated packing, the file's own for --in
  std::string law, source;  // source: the input, or how the packing was generated
  bool tiled = false;       // the generated packing is a tiling of a compressed one
  PackingMeasures measures;  // of the start (a tiling: of its tile)
  double time_step = 0.0;
  std::vector<BenchTiming> timings;
  bool identical = true;     // the final states of every thread count are bitwise equal
  nlohmann::json summary;    // {"particle_steps_per_s": ..., "runs": [...], ...}
};

// Validates the request (InputError naming the option), builds or reads the
// start, and times it. With `keep_dir`, the start state is kept there as
// packing.h5 and packing.data (for bench/peers/lammps).
BenchResult run_bench(const BenchRequest& request, const std::optional<std::filesystem::path>& keep_dir);

}  // namespace granpack

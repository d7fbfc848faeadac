// Small builders shared by the tests.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "dynamics/parallel.h"
#include "core/random_gas.h"
#include "dynamics/system.h"

namespace granpack::testing {

// A System of n glass grains (bidisperse, the default material) placed by
// `spec`'s random gas, with neighbour skin skin_fraction R_min.
inline System system_from_gas(GasSpec spec, std::uint64_t seed, const ContactLaw& law, double skin_fraction = 0.1) {
  Random rng(seed);
  Gas gas = random_gas(spec, Material{}, rng);
  const double skin = skin_fraction * gas.particles.min_radius();
  return System(gas.cell, std::move(gas.particles), law, skin);
}

// A random gas of n glass grains at packing fraction phi (overlaps allowed).
inline System gas_system(std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                         double skin_fraction = 0.1) {
  GasSpec spec;
  spec.n = n;
  spec.dim = dim;
  spec.packing_fraction = phi;
  return system_from_gas(spec, seed, law, skin_fraction);
}

// The starting gas of a preparation: no overlaps, phi = 0.3 (3D) or 0.5 (2D).
inline System dilute_gas_system(std::size_t n, int dim, std::uint64_t seed, const ContactLaw& law) {
  GasSpec spec;
  spec.n = n;
  spec.dim = dim;
  spec.packing_fraction = dim == 3 ? 0.3 : 0.5;
  spec.non_overlapping = true;
  return system_from_gas(spec, seed, law);
}

// Random velocities and spins of the given scale with zero total momentum.
inline void shake(System& s, double speed, std::uint64_t seed) {
  Random rng(seed);
  auto& p = s.particles();
  Vec3 total = Vec3::Zero();
  double mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] = speed * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), s.dim() == 3 ? rng.uniform(-1, 1) : 0.0);
    p.omega[i] = (speed / p.radius[i]) * Vec3(s.dim() == 3 ? rng.uniform(-1, 1) : 0.0, s.dim() == 3 ? rng.uniform(-1, 1) : 0.0, rng.uniform(-1, 1));
    total += p.mass[i] * p.velocity[i];
    mass += p.mass[i];
  }
  for (auto& v : p.velocity) v -= total / mass;
}

// While alive, every parallel loop uses threads even for small systems, so
// thread-count independence is tested on systems that run fast.
struct ThreadSmallSystems {
  std::size_t saved = parallel_min_grains();
  ThreadSmallSystems() { parallel_min_grains() = 0; }
  ~ThreadSmallSystems() { parallel_min_grains() = saved; }
};

// A fresh scratch directory for one test.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const char* base = std::getenv("GRANPACK_TEST_TMP");
  std::filesystem::path dir = std::filesystem::path(base ? base : "/tmp/granpack-tests") / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace granpack::testing

#include <sys/wait.h>

#include <fstream>
#include <sstream>

namespace granpack::testing {

struct CommandResult {
  int exit_code;
  std::string output;  // stdout and stderr together
};

// Runs `granpack <arguments>` (the binary under test, GRANPACK_BIN).
inline CommandResult run_granpack(const std::string& arguments, const std::filesystem::path& scratch) {
  const std::filesystem::path log = scratch / "command.log";
  const std::string cmd = std::string("'") + std::getenv("GRANPACK_BIN") + "' " + arguments + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

}  // namespace granpack::testing

// The model a command or a Python function runs (a TOML file with the
// command line's or the arguments' overrides), the seeded random gas of its
// grains that every preparation starts from (docs/preparation.md), and its
// time step.
#pragma once

#include <cstdint>
#include <string>

#include "dynamics/system.h"
#include "io/model_config.h"

namespace granpack {

// The model of the TOML file at `config_path` (empty: the defaults, glass)
// with the overrides applied and the law validated (InputError naming the
// option). finish() (unknown keys) is left to the caller.
io::Model read_model(const std::string& config_path, const io::ModelOverrides& overrides);

// A seeded, non-overlapping random gas of the model's grains at packing
// fraction phi, in a cell with the given side ratios, as a System with the
// given law. Refuses (InputError naming --N) a gas larger than the memory.
System make_gas_system(const io::Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect = Vec3::Ones());

// The model's time step, dt = a R_min (rho/mu)^(1/2) (Appendix D).
double model_time_step(const io::Model& model, const System& system);

}  // namespace granpack

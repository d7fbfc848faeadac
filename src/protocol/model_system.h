// Systems of a model's grains: the seeded random gas every preparation
// starts from (docs/preparation.md), and the model's time step.
#pragma once

#include <cstdint>

#include "dynamics/system.h"
#include "io/model_config.h"

namespace granpack {

// A seeded, non-overlapping random gas of the model's grains at packing
// fraction phi, in a cell with the given side ratios, as a System with the
// given law. Refuses (InputError naming --N) a gas larger than the memory.
System make_gas_system(const io::Model& model, std::size_t n, int dim, double phi, std::uint64_t seed, const ContactLaw& law,
                       const Vec3& aspect = Vec3::Ones());

// The model's time step, dt = a R_min (rho/mu)^(1/2) (Appendix D).
double model_time_step(const io::Model& model, const System& system);

}  // namespace granpack

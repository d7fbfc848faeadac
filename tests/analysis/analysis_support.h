// Small jammed packings for the microstructure tests, prepared with the
// library's FIRE servo (frictionless) as tests/test_moduli.cpp does.
#pragma once

#include "dynamics/time_step.h"
#include "protocol/preparation.h"
#include "test_support.h"

namespace granpack::testing {

// n glass grains at pressure p [Pa] (2D: [N/m]), force balance to `tolerance`.
inline System frictionless_packing(std::size_t n, int dim, double p, std::uint64_t seed, double tolerance) {
  const Material glass;
  System packing = dilute_gas_system(n, dim, seed, ContactLaw::frictionless(glass));
  PreparationSettings s;
  s.target_pressure = p;
  s.relaxer = Relaxer::Fire;
  s.time_step = paper_time_step(0.1, packing.particles().min_radius(), glass);
  s.compression_rate = 1e-5 / s.time_step;
  s.damping = {2e-3 / s.time_step, 2e-3 / s.time_step};
  s.force_tolerance = tolerance;
  const PreparationResult r = prepare_packing(packing, s);
  if (!r.converged) throw std::runtime_error("test packing did not converge: " + r.diagnosis);
  return packing;
}

}  // namespace granpack::testing

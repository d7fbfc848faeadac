// The valid inputs that the bad-input tests corrupt (test_bad_input.cpp,
// test_malformed_input.cpp): a 50-grain gas as a LAMMPS dump and as
// packing.h5, in a fresh scratch directory named after the running test.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>

#include "dynamics/integrator.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "test_support.h"

namespace granpack::testing {

struct GoodInputs {
  std::filesystem::path dir, dump, h5;
};

inline GoodInputs write_good_inputs() {
  GoodInputs g;
  g.dir = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  System s = gas_system(50, 3, 0.3, 1, ContactLaw::from_material(Material{}));
  prime_forces(s);
  g.dump = g.dir / "good.dump";
  g.h5 = g.dir / "good.h5";
  io::write_lammps_dump(g.dump, s.cell(), s.particles(), 0);
  io::write_state_file(g.h5, s, io::RunRecord{});
  return g;
}

}  // namespace granpack::testing

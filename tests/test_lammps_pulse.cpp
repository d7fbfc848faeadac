// Sound pulses on LAMMPS (protocol/lammps_pulse.h) against the same pulses
// run by granpack (sound_pulse.h run_pulse), on the N = 4000 frictionless
// sample at 1 MPa: the signals of every plane, sample by sample, on one
// rank and on two (domain decomposition under mpirun). Without LAMMPS the
// tests fail, naming the package.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "io/state_file.h"
#include "lammps_runner.h"
#include "measure/packing_measures.h"
#include "protocol/lammps_pulse.h"
#include "protocol/strain_step.h"
#include "response/vibrational_modes.h"
#include "test_support.h"

namespace granpack {
namespace {

const std::string kData = GRANPACK_TEST_DATA;

class LammpsPulse : public ::testing::Test {
 protected:
  void SetUp() override {
    if (testing::lammps_executable().empty())
      FAIL() << "LAMMPS (lmp) not found: install the Debian package 'lammps' (scripts/install-deps.sh installs it; "
                "`make check` runs it) to run the pulses on LAMMPS";
  }
  // The linearity check's short pulse (the first four planes), 12 diameters long.
  static PulseSettings short_pulse(const System& s, Polarisation pol) {
    PulseSettings ps;
    ps.polarisation = pol;
    ps.strain = 1e-7;
    ps.speed = pol == Polarisation::longitudinal ? 480.0 : 120.0;  // near the packing's own (docs/sound.md)
    const double d = 2.0 * s.particles().mean_radius();
    ps.wavelength = 12.0 * d;
    ps.slab = d;
    ps.time_step = 0.2 / std::sqrt(highest_frequency_squared_bound(s, s.law().has_tangential() ? s.law().alpha : 0.0));
    ps.planes_recorded = 4;
    return ps;
  }
  // max |s_granpack - s_lammps| / max |s_granpack| over all samples and planes.
  static double signal_difference(const System& s, Polarisation pol, int ranks, const std::string& name) {
    LammpsSettings ls;
    ls.executable = testing::lammps_executable();
    ls.ranks = ranks;
    ls.directory = testing::scratch_dir(name);
    LammpsPulseEngine engine(ls);
    const PulseSettings ps = short_pulse(s, pol);
    const PulseRecord ours = run_pulse(s, ps, 1), theirs = engine.run(s, ps, 1, {});
    EXPECT_EQ(ours.signal.rows(), theirs.signal.rows());
    EXPECT_EQ(ours.plane_grains, theirs.plane_grains);
    if (ours.signal.rows() != theirs.signal.rows()) return 1.0;
    const double peak = ours.signal.cwiseAbs().maxCoeff();
    EXPECT_GT(peak, 0.0);
    return (ours.signal - theirs.signal).cwiseAbs().maxCoeff() / peak;
  }
};

System sound_sample() { return io::read_state_file(kData + "/3d_sound_1MPa/packing.h5").system; }

// Frictionless: the same forces (Hertz, docs/validation.md) and the same
// velocity Verlet, so the signals agree to the round-off of the positions:
// a signal of 5e-11 m is a difference of coordinates up to L = 0.04 m, whose
// last bits (ulp 7e-18 m) are 1e-7 of it. Measured 3.3e-7 (longitudinal,
// one rank), 3.4e-7 (two) and 4.7e-7 (transverse, two); bound 2e-6.
TEST_F(LammpsPulse, FrictionlessSignalsEqualGranpacksToRoundOff) {
  const System s = sound_sample();
  const std::pair<Polarisation, int> runs[] = {
      {Polarisation::longitudinal, 1}, {Polarisation::longitudinal, 2}, {Polarisation::transverse, 2}};
  for (const auto& [pol, ranks] : runs) {
    const double diff = signal_difference(s, pol, ranks, fmt::format("lammps_pulse_{}_{}", to_string(pol), ranks));
    std::printf("frictionless %s, %d rank(s): signals differ by %.3g of their peak\n", to_string(pol), ranks, diff);
    EXPECT_LT(diff, 2e-6);
  }
}

// Fresh springs (the strain steps' law at alpha = 1): LAMMPS applies the
// tangential force at the contact point, R - xi from each centre, granpack
// at R n (docs/validation.md), so torques differ by the relative amount
// xi/R. Measured 1.5e-4 (longitudinal) and 3.2e-4 (transverse) of the peak,
// with the largest xi/R 3.2e-3: a tenth of it. Bound 0.3 xi/R.
TEST_F(LammpsPulse, FreshSpringSignalsAgreeWithinTheTorqueArmDifference) {
  const System s = moduli_state(sound_sample(), ModuliLaw{.alpha = 1.0, .friction = kModuliFriction});
  const double max_xi_ratio = measure_packing(s).max_overlap_ratio;
  for (Polarisation pol : {Polarisation::longitudinal, Polarisation::transverse}) {
    const double diff = signal_difference(s, pol, 1, fmt::format("lammps_pulse_springs_{}", to_string(pol)));
    std::printf("fresh springs %s: signals differ by %.3g of their peak (largest xi/R %.3g)\n", to_string(pol), diff,
                max_xi_ratio);
    EXPECT_LT(diff, 0.3 * max_xi_ratio);
  }
}

// A data file carries no tangential history: springs that hold force are refused.
TEST_F(LammpsPulse, RefusesSpringsThatCarryForce) {
  const System s = io::read_state_file(kData + "/3d_frictional/packing.h5").system;
  LammpsSettings ls;
  ls.executable = testing::lammps_executable();
  ls.directory = testing::scratch_dir("lammps_pulse_refused");
  const LammpsPulseEngine engine(ls);
  EXPECT_THROW(engine.check(s), InputError);
  EXPECT_NO_THROW(engine.check(sound_sample()));
}

}  // namespace
}  // namespace granpack

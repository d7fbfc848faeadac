// packing.h5 restart: 1000 steps straight versus 500 steps, write,
// read, 500 more must give the same bits, with 1 and with 2 threads, with the
// no-slip and with the microslip law (Appendix A, whose per-contact state
// the file must carry too); and the LAMMPS dump round trip keeps every
// coordinate.
#include <gtest/gtest.h>
#include <fmt/format.h>
#include <omp.h>

#include "dynamics/integrator.h"
#include "dynamics/time_step.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "test_support.h"

namespace granpack {
namespace {

// A frictional, loaded, moving packing under a small shear rate, so that the
// restart must carry contact history, neighbour list, cell deformation and
// velocities; sort_interval 1 reorders grains at every rebuild.
System moving_packing(double& dt, TangentialLaw tangential) {
  ContactLaw law = ContactLaw::from_material(Material{});
  law.tangential = tangential;
  System s = testing::gas_system(300, 3, 0.62, 3, law);
  s.set_sort_interval(1);
  testing::shake(s, 0.05, 5);
  dt = paper_time_step(0.02, s.particles().min_radius(), Material{});
  return s;
}

Mat3 shear_increment() {
  Mat3 de = Mat3::Zero();
  de(0, 1) = de(1, 0) = 2e-6;
  return de;
}

void advance(System& s, double dt, int steps) {
  const GlobalDamping damping{1e5, 1e5};
  for (int k = 0; k < steps; ++k) velocity_verlet_step(s, dt, shear_increment(), damping);
}

void expect_same_bits(const System& a, const System& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.cell().matrix(), b.cell().matrix());
  EXPECT_EQ(a.particles().id, b.particles().id);
  EXPECT_EQ(a.particles().position, b.particles().position);
  EXPECT_EQ(a.particles().velocity, b.particles().velocity);
  EXPECT_EQ(a.particles().omega, b.particles().omega);
  EXPECT_EQ(a.particles().force, b.particles().force);
  EXPECT_EQ(a.particles().torque, b.particles().torque);
  EXPECT_EQ(a.history(), b.history());
  ASSERT_EQ(a.microslip().size(), b.microslip().size());
  for (std::size_t p = 0; p < a.microslip().size(); ++p) {
    const MicroslipState &x = a.microslip()[p], &y = b.microslip()[p];
    EXPECT_TRUE(x.direction == y.direction && x.reversal_unload == y.reversal_unload &&
                x.reversal_reload == y.reversal_reload && x.normal_previous == y.normal_previous && x.stage == y.stage)
        << "microslip state of pair " << p;
  }
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
}

class Restart : public ::testing::TestWithParam<std::pair<int, TangentialLaw>> {};

TEST_P(Restart, ContinuingFromPackingH5GivesTheSameBits) {
  const auto [threads, tangential] = GetParam();
  const testing::ThreadSmallSystems thread_small_systems;
  const auto dir = testing::scratch_dir(fmt::format("restart_{}_{}", threads, to_string(tangential)));
  double dt = 0.0;
  System start = moving_packing(dt, tangential);
  prime_forces(start);

  omp_set_num_threads(1);
  System straight = start;
  advance(straight, dt, 1000);

  omp_set_num_threads(threads);
  System first = start;
  advance(first, dt, 500);
  io::RunRecord record;
  record.time_step = dt;
  io::write_state_file(dir / "packing.h5", first, record);
  io::LoadedState loaded = io::read_state_file(dir / "packing.h5");
  EXPECT_EQ(loaded.record.time_step, dt);
  expect_same_bits(first, loaded.system);
  loaded.system.set_sort_interval(1);
  advance(loaded.system, dt, 500);
  expect_same_bits(straight, loaded.system);
  EXPECT_GT(straight.neighbor_builds(), 1u) << "the run must rebuild (and reorder) to test the carried history";
  EXPECT_GT(straight.stored_history().size(), 100u) << "the run must carry tangential history";
  EXPECT_EQ(straight.microslip().empty(), tangential != TangentialLaw::Microslip);
  omp_set_num_threads(2);
}

INSTANTIATE_TEST_SUITE_P(ThreadsAndLaws, Restart,
                         ::testing::Values(std::pair{1, TangentialLaw::Mindlin}, std::pair{2, TangentialLaw::Mindlin},
                                           std::pair{2, TangentialLaw::Microslip}));

TEST(LammpsDump, RoundTripKeepsEveryBit) {
  const auto dir = testing::scratch_dir("dump_round_trip");
  double dt = 0.0;
  System s = moving_packing(dt, TangentialLaw::Mindlin);
  prime_forces(s);
  for (auto& x : s.particles().position) x = s.cell().wrap(x);
  io::write_lammps_dump(dir / "a.dump", s.cell(), s.particles(), 7);
  const io::DumpFrame f = io::read_lammps_dump(dir / "a.dump", 3);
  EXPECT_EQ(f.timestep, 7);
  EXPECT_EQ(f.particles.id, s.particles().id);
  EXPECT_EQ(f.particles.radius, s.particles().radius);
  // A cube needs no rotation, and %.17g round-trips doubles exactly.
  EXPECT_EQ(f.particles.position, s.particles().position);
  EXPECT_EQ(f.particles.velocity, s.particles().velocity);
  EXPECT_EQ(f.particles.force, s.particles().force);
}

TEST(LammpsDump, TriclinicCellRotatesIntoLammpsFrameWithoutChangingDistances) {
  Mat3 H;
  H << 1.0, 0.1, 0.0, 0.05, 1.1, 0.2, 0.0, -0.1, 0.9;
  const Cell cell(3, H);
  const io::LammpsFrame f = io::lammps_frame(cell);
  // Q^T H = R upper triangular with a positive diagonal, Q orthogonal.
  EXPECT_LT((f.rotation * H - f.upper).norm(), 1e-14);
  EXPECT_LT((f.rotation * f.rotation.transpose() - Mat3::Identity()).norm(), 1e-14);
  EXPECT_EQ(f.upper(1, 0), 0.0);
  EXPECT_EQ(f.upper(2, 0), 0.0);
  EXPECT_EQ(f.upper(2, 1), 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_GT(f.upper(k, k), 0.0);
}

}  // namespace
}  // namespace granpack

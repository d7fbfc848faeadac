// Integrator and force loop on small systems: a head-on Hertz collision
// (energy and restitution), momentum conservation in a periodic packing,
// bitwise independence of the thread count, the pair loop's instantiations
// against the reference kernel, and tiled packings.
#include <gtest/gtest.h>

#include <omp.h>

#include "core/error.h"
#include "core/tiling.h"
#include "dynamics/integrator.h"
#include "dynamics/time_step.h"
#include "test_support.h"

using namespace granpack;
using granpack::testing::gas_system;
using granpack::testing::shake;

namespace {

constexpr double kDefaultStepFactor = 0.1;  // the `a` of Appendix D that granpack uses by default

System two_spheres(double speed) {
  Particles p;
  p.resize(2);
  p.id = {1, 2};
  p.radius = {0.105e-3, 0.095e-3};
  const Material glass;
  p.assign_mass(glass);
  const double gap = 1e-6;
  p.position[0] = Vec3(1e-3, 1e-3, 1e-3);
  p.position[1] = p.position[0] + Vec3(p.radius[0] + p.radius[1] + gap, 0, 0);
  // Centre-of-mass frame, approaching along x.
  p.velocity[0] = Vec3(speed * p.mass[1] / (p.mass[0] + p.mass[1]), 0, 0);
  p.velocity[1] = Vec3(-speed * p.mass[0] / (p.mass[0] + p.mass[1]), 0, 0);
  return System(Cell::cube(3, 2e-3), std::move(p), ContactLaw::from_material(glass), 1e-5);
}

}  // namespace

TEST(Collision, HeadOnHertzConservesEnergyAndRestitutionIsOne) {
  for (double speed : {0.01, 0.1, 1.0}) {
    System s = two_spheres(speed);
    const double dt = paper_time_step(kDefaultStepFactor, s.particles().min_radius(), Material{});
    prime_forces(s);
    const double e0 = s.kinetic_energy() + s.elastic_energy();
    double worst = 0.0;
    bool touched = false;
    for (int k = 0; k < 2000000; ++k) {
      const ForceSummary f = velocity_verlet_step(s, dt, Mat3::Zero(), GlobalDamping{});
      if (f.contacts > 0) {
        touched = true;
        worst = std::max(worst, std::abs(s.kinetic_energy() + s.elastic_energy() - e0) / e0);
      } else if (touched) {
        break;
      }
    }
    ASSERT_TRUE(touched);
    const auto& v = s.particles().velocity;
    const double e_final = s.kinetic_energy();
    // Velocity Verlet is symplectic: the energy error during contact is
    // O((omega dt)^2) with omega dt < 0.05 here, and returns after contact.
    EXPECT_LT(worst, 1e-3) << "speed " << speed;
    EXPECT_NEAR(e_final, e0, 1e-6 * e0) << "speed " << speed;
    const double restitution = (v[1].x() - v[0].x()) / speed;
    EXPECT_NEAR(restitution, 1.0, 1e-6) << "speed " << speed;
  }
}

TEST(Periodic, MomentumIsConservedWithoutGlobalDamping) {
  for (int dim : {2, 3}) {
    ContactLaw law = ContactLaw::from_material(Material{});
    System s = gas_system(400, dim, dim == 3 ? 0.58 : 0.80, 3, law);
    shake(s, 0.05, 9);
    const double dt = paper_time_step(0.05, s.particles().min_radius(), Material{});
    prime_forces(s);
    auto momentum = [&] {
      Vec3 P = Vec3::Zero();
      for (std::size_t i = 0; i < s.size(); ++i) P += s.particles().mass[i] * s.particles().velocity[i];
      return P;
    };
    // Pair forces enter i and j with opposite signs, so each step's total
    // impulse is zero up to the rounding of the sums: |dP| stays below a few
    // ulps (2^-52 = 2.2e-16) of the impulses exchanged, summed over steps.
    double impulses = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) impulses += s.particles().mass[i] * s.particles().velocity[i].norm();
    const Vec3 P0 = momentum();
    std::size_t contacts = 0;
    for (int k = 0; k < 300; ++k) {
      contacts = velocity_verlet_step(s, dt, Mat3::Zero(), GlobalDamping{}).contacts;
      for (const Vec3& f : s.particles().force) impulses += f.norm() * dt;
    }
    ASSERT_GT(contacts, 0u);
    EXPECT_LT((momentum() - P0).norm(), 1e-15 * impulses) << "dim " << dim;
    if (dim == 2) {
      for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s.particles().position[i].z(), 0.0);
    }
  }
}

TEST(Periodic, ThreadCountDoesNotChangeABit) {
  const granpack::testing::ThreadSmallSystems thread_small_systems;
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    ContactLaw law = ContactLaw::from_material(Material{});
    System s = gas_system(1500, 3, 0.6, 21, law);
    shake(s, 0.02, 4);
    const double dt = paper_time_step(0.05, s.particles().min_radius(), Material{});
    Mat3 de = Mat3::Zero();
    de(0, 1) = de(1, 0) = 1e-7;
    GlobalDamping damping{1e4, 1e4};
    prime_forces(s);
    ForceSummary f;
    for (int k = 0; k < 200; ++k) f = velocity_verlet_step(s, dt, de, damping);
    return std::make_pair(s.particles().position, f.stress);
  };
  const auto one = run(1);
  const auto two = run(2);
  omp_set_num_threads(omp_get_num_procs());
  ASSERT_EQ(one.first.size(), two.first.size());
  for (std::size_t i = 0; i < one.first.size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(one.first[i][c], two.first[i][c]) << "grain " << i;
  EXPECT_EQ(one.second, two.second);
}

TEST(TimeStep, FlagsAStepTooLargeForTheStiffestContact) {
  ForceSummary f;
  f.max_contact_frequency2 = 1e14;  // omega = 1e7 /s
  EXPECT_TRUE(check_time_step(1e-8, f).ok);
  const TimeStepCheck bad = check_time_step(1e-7, f);
  EXPECT_FALSE(bad.ok);
  EXPECT_NEAR(bad.safe_dt, 3e-8, 1e-20);
  EXPECT_NE(bad.message().find("use dt <="), std::string::npos);
}

// The vectorised pair passes (dynamics/system.h PairKernel) against the
// reference kernel, on the same state: a shaken, sheared dense gas with
// tangential history built over 50 steps, then one more step with each.
// The passes evaluate the same expressions, branches made selections. The
// vector code fuses multiply-adds where the scalar code does not and sums
// the stress lane by lane, so the promise is round-off, not bits. Measured
// with GCC 12 -O3 -march=native (AVX-512), 3D and 2D: frictionless 4.5e-16
// and 2.7e-16 of the largest force (stress 1.3e-15, 3.1e-16), Mindlin
// 4.2e-16 and 5.2e-16 (6.4e-16, 1.5e-16): a few ulps of sums over about
// ten contacts. Bound 1e-14, about 8x the largest measured, for other
// vector widths' orders of summation.
TEST(PairKernel, EachInstantiationGivesTheReferenceForces) {
  const Material glass;
  ContactLaw frictionless = ContactLaw::frictionless(glass);
  ContactLaw mindlin = ContactLaw::from_material(glass);
  ContactLaw microslip = mindlin;
  microslip.tangential = TangentialLaw::Microslip;
  ContactLaw damped = mindlin;
  damped.damping.brilliantov_A = 1e-7;
  EXPECT_EQ(pair_kernel_for(frictionless), PairKernel::HertzFrictionless);
  EXPECT_EQ(pair_kernel_for(mindlin), PairKernel::HertzMindlin);
  EXPECT_EQ(pair_kernel_for(microslip), PairKernel::Reference);
  EXPECT_EQ(pair_kernel_for(damped), PairKernel::Reference);
  for (int dim : {2, 3})
    for (const ContactLaw& law : {frictionless, mindlin}) {
      System s = gas_system(400, dim, dim == 3 ? 0.62 : 0.84, 5, law);
      shake(s, 0.05, 11);
      const double dt = paper_time_step(0.05, s.particles().min_radius(), glass);
      Mat3 de = Mat3::Zero();
      de(0, 1) = de(1, 0) = 1e-6;
      s.use_pair_kernel(PairKernel::Reference);
      prime_forces(s);
      for (int k = 0; k < 50; ++k) velocity_verlet_step(s, dt, de, GlobalDamping{});
      System fast = s;
      fast.use_pair_kernel(std::nullopt);
      const ForceSummary ref = velocity_verlet_step(s, dt, de, GlobalDamping{});
      const ForceSummary got = velocity_verlet_step(fast, dt, de, GlobalDamping{});
      ASSERT_GT(ref.contacts, 0u);
      EXPECT_EQ(ref.contacts, got.contacts);
      double largest = 0.0, worst = 0.0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        largest = std::max(largest, s.particles().force[i].norm());
        worst = std::max(worst, (s.particles().force[i] - fast.particles().force[i]).norm());
        worst = std::max(worst, (s.particles().torque[i] - fast.particles().torque[i]).norm() / s.particles().radius[i]);
      }
      for (std::size_t p = 0; p < s.history().size(); ++p) worst = std::max(worst, (s.history()[p] - fast.history()[p]).norm());
      std::printf("dim %d, %s: largest difference / largest force %.2g, stress %.2g\n", dim, law.describe().c_str(),
                  worst / largest, (ref.stress - got.stress).norm() / ref.stress.norm());
      EXPECT_LT(worst, 1e-14 * largest) << "dim " << dim << ", " << law.describe() << ": " << worst / largest;
      EXPECT_LT((ref.stress - got.stress).norm(), 1e-14 * ref.stress.norm());
    }
}

// core/tiling.h: every copy of a grain sees the same neighbours as the
// grain in its tile, so it feels the same force and torque, and the tiled
// cell carries the same stress. The pair order differs between the two
// lists, so the sums agree to round-off: bound 1e-12 of the largest force
// (a few ulps of sums over ~10 contacts), in 3D and 2D.
TEST(Tiling, CopiesFeelTheForcesOfTheirTile) {
  for (int dim : {2, 3}) {
    const ContactLaw law = ContactLaw::from_material(Material{});
    System tile = gas_system(300, dim, dim == 3 ? 0.62 : 0.84, 8, law);
    shake(tile, 0.05, 3);
    const double dt = paper_time_step(0.05, tile.particles().min_radius(), Material{});
    prime_forces(tile);
    for (int k = 0; k < 20; ++k) velocity_verlet_step(tile, dt, Mat3::Zero(), GlobalDamping{});  // tangential springs
    // The copies start with fresh springs: compare the normal forces of a static evaluation.
    tile.clear_history();
    const ForceSummary tile_forces = prime_forces(tile);
    const std::array<int, 3> copies{2, 3, dim == 3 ? 2 : 1};
    TiledPacking tiled = tile_packing(tile.cell(), tile.particles(), copies);
    const std::size_t count = static_cast<std::size_t>(copies[0] * copies[1] * copies[2]);
    ASSERT_EQ(tiled.particles.size(), count * tile.size());
    System big(tiled.cell, std::move(tiled.particles), law, tile.neighbors().skin());
    const ForceSummary big_forces = prime_forces(big);
    EXPECT_EQ(big_forces.contacts, count * tile_forces.contacts);
    EXPECT_NEAR(big.cell().volume(), static_cast<double>(count) * tile.cell().volume(), 1e-12 * big.cell().volume());
    // Grains are sorted spatially when the list is built: match copies by id.
    const Index stride = *std::max_element(tile.particles().id.begin(), tile.particles().id.end()) + 1;
    std::vector<std::size_t> by_id(static_cast<std::size_t>(stride));
    for (std::size_t i = 0; i < tile.size(); ++i) by_id[static_cast<std::size_t>(tile.particles().id[i])] = i;
    double largest = 0.0, worst = 0.0;
    for (const Vec3& f : tile.particles().force) largest = std::max(largest, f.norm());
    for (std::size_t k = 0; k < big.size(); ++k) {
      const std::size_t i = by_id[static_cast<std::size_t>(big.particles().id[k] % stride)];
      worst = std::max(worst, (big.particles().force[k] - tile.particles().force[i]).norm());
    }
    EXPECT_LT(worst, 1e-12 * largest) << "dim " << dim;
    EXPECT_LT((big_forces.stress - tile_forces.stress).norm(), 1e-12 * tile_forces.stress.norm()) << "dim " << dim;
  }
  const System tile = gas_system(50, 2, 0.5, 1, ContactLaw::from_material(Material{}));
  EXPECT_THROW(tile_packing(tile.cell(), tile.particles(), {2, 2, 2}), InputError);
  EXPECT_THROW(tile_packing(tile.cell(), tile.particles(), {0, 1, 1}), InputError);
}

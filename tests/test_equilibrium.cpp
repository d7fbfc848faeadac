// The equilibrium verdict (measure/equilibrium.h, docs/preparation.md
// "Equilibrium") against closed forms on hand-built configurations: the
// force ratio over all grains (a chain of three, a dimer, a grain without
// contacts), the torque ratio of a frictional pair, the Z floor in 2D and
// 3D with and without friction, and the rule that a state without a rigid
// backbone (all rattlers, or no contacts at all) is never at equilibrium.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "dynamics/integrator.h"
#include "measure/equilibrium.h"
#include "response/response_support.h"
#include "test_support.h"

namespace granpack {
namespace {

constexpr double kR = 1e-4;  // [m]
const EquilibriumTolerances kDefaults;

// Grains of the given radii at the given positions, in a periodic cube of
// side 40 R (all of them far from its faces), forces primed.
System hand_built(const std::vector<Vec3>& x, const std::vector<double>& radius, const ContactLaw& law) {
  Particles p;
  p.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    p.position[k] = Vec3::Constant(20 * kR) + x[k];
    p.radius[k] = radius[k];
    p.id[k] = static_cast<Index>(k);
  }
  p.assign_mass(Material{});
  System s(Cell::cube(3, 40 * kR), std::move(p), law, 0.1 * kR);
  prime_forces(s);
  return s;
}

std::vector<std::string> failed(const EquilibriumVerdict& v) {
  std::vector<std::string> names;
  for (const auto& c : v.criteria)
    if (!c.ok) names.push_back(c.name);
  return names;
}

const ContactLaw kFrictionless = ContactLaw::frictionless(Material{});

// (b) Three equal grains in a line with overlaps xi_1 != xi_2 and a fourth
// without contacts. The end grains carry |F_1| and |F_2|, the middle one
// |F_1 - F_2|, the lone grain nothing: over all four grains,
// ratio = (F_1 + F_2 + |F_1 - F_2|) / 4 / ((F_1 + F_2) / 2) = max(F_1, F_2) / (F_1 + F_2).
TEST(ForceRatio, ChainOfThreeAndALoneGrainInClosedForm) {
  const double d1 = 2 * kR * (1 - 1e-3), d2 = 2 * kR * (1 - 2e-3);
  const System s = hand_built({{-d1, 0, 0}, {0, 0, 0}, {d2, 0, 0}, {0, 8 * kR, 0}}, {kR, kR, kR, kR}, kFrictionless);
  const auto contacts = contact_records(s);
  ASSERT_EQ(contacts.size(), 2u);
  const double F1 = contacts[0].force_on_j.norm(), F2 = contacts[1].force_on_j.norm();
  ASSERT_GT(std::abs(F1 - F2), 0.1 * std::max(F1, F2));  // the two overlaps differ by 2x

  double sum = 0.0;  // grain by grain: the ends, the middle, the lone grain
  for (const Vec3& f : s.particles().force) sum += f.norm();
  EXPECT_NEAR(sum, F1 + F2 + std::abs(F1 - F2), 1e-12 * sum);

  const PackingMeasures m = measure_packing(s, contacts);
  EXPECT_NEAR(m.mean_contact_force, (F1 + F2) / 2, 1e-12 * F1);
  EXPECT_NEAR(m.unbalanced_force_ratio, std::max(F1, F2) / (F1 + F2), 1e-12);
  EXPECT_EQ(m.torque_ratio, 0.0);  // frictionless: no torques
  EXPECT_EQ(m.coordination.rattlers, 4u);  // every grain is a rattler, and every one counts
}

// A dimer: each grain carries the one contact force, so the ratio is 1;
// frictionless, the verdict has no torque criterion.
TEST(ForceRatio, DimerIsOne) {
  const System s = hand_built({{0, 0, 0}, {2 * kR * (1 - 1e-3), 0, 0}}, {kR, kR}, kFrictionless);
  const PackingMeasures m = measure_packing(s);
  EXPECT_NEAR(m.unbalanced_force_ratio, 1.0, 1e-12);
  EXPECT_EQ(equilibrium_verdict(s, m, std::nullopt, kDefaults).find("torque_ratio"), nullptr);
}

// (a) Without contacts the ratio is infinite, and the verdict false.
TEST(ForceRatio, NoContactsIsInfiniteAndNeverBalanced) {
  const System s = hand_built({{0, 0, 0}, {5 * kR, 0, 0}, {0, 5 * kR, 0}, {0, 0, 5 * kR}}, {kR, kR, kR, kR}, kFrictionless);
  const PackingMeasures m = measure_packing(s);
  EXPECT_EQ(m.coordination.contacts, 0u);
  EXPECT_TRUE(std::isinf(m.unbalanced_force_ratio));
  const EquilibriumVerdict v = equilibrium_verdict(s, m, std::nullopt, kDefaults);
  EXPECT_FALSE(v.at_equilibrium);
  EXPECT_FALSE(v.has_backbone);
  ASSERT_NE(v.find("force_ratio"), nullptr);
  EXPECT_FALSE(v.find("force_ratio")->ok);
  EXPECT_NE(v.summary().find("no contacts"), std::string::npos) << v.summary();
  EXPECT_EQ(failed(v), (std::vector<std::string>{"force_ratio", "backbone_fraction", "Z_nonrattler"}));
}

// (c) A frictional pair of unequal radii with a tangential spring F_t
// normal to the branch: each grain feels the torque R_own n x F_t
// (contact/pair_kernel.h), so |T_i| / R_i = |F_t| on both and
// torque ratio = |F_t| / |f| with |f| = (F_n^2 + F_t^2)^(1/2); the net
// force on each grain is the contact force f: force ratio 1.
TEST(TorqueRatio, FrictionalPairInClosedForm) {
  const double R1 = 1.05 * kR, R2 = 0.95 * kR;
  System s = hand_built({{0, 0, 0}, {(R1 + R2) * (1 - 1e-3), 0, 0}}, {R1, R2}, ContactLaw::from_material(Material{}));
  ASSERT_TRUE(s.law().has_tangential());
  const auto before = contact_records(s);
  ASSERT_EQ(before.size(), 1u);
  const double Fn = before[0].normal_force;
  const double Ft = 0.1 * Fn;  // below mu_f F_n = 0.3 F_n: no sliding
  ASSERT_EQ(s.restore_history({{before[0].i, before[0].j, Vec3(0, Ft, 0), {}}}), 0u);
  s.compute_forces(StepIncrement{});  // static: the spring is read, not loaded further

  const auto contacts = contact_records(s);
  ASSERT_NEAR(contacts[0].tangential_force.norm(), Ft, 1e-12 * Ft);
  ASSERT_FALSE(contacts[0].sliding);
  for (std::size_t g = 0; g < 2; ++g)
    EXPECT_NEAR(s.particles().torque[g].norm() / s.particles().radius[g], Ft, 1e-12 * Ft) << "grain " << g;
  const PackingMeasures m = measure_packing(s, contacts);
  EXPECT_NEAR(m.torque_ratio, Ft / std::hypot(Fn, Ft), 1e-12);
  EXPECT_NEAR(m.unbalanced_force_ratio, 1.0, 1e-12);

  // Friction brings the torque criterion; a frictional dimer has no backbone either.
  const EquilibriumVerdict v = equilibrium_verdict(s, m, std::nullopt, kDefaults);
  ASSERT_NE(v.find("torque_ratio"), nullptr);
  EXPECT_FALSE(v.find("torque_ratio")->ok);
  EXPECT_FALSE(v.has_backbone);
}

// (a) A dilute gas with a few touching pairs: every grain is a rattler, no backbone.
TEST(Verdict, DiluteGasWithTouchingPairsHasNoBackbone) {
  System gas = testing::gas_system(60, 3, 0.1, 2, kFrictionless);
  prime_forces(gas);
  const PackingMeasures m = measure_packing(gas);
  ASSERT_GT(m.coordination.contacts, 0u);
  EXPECT_EQ(m.coordination.rattlers, gas.size());
  const EquilibriumVerdict v = equilibrium_verdict(gas, m, std::nullopt, kDefaults);
  EXPECT_FALSE(v.at_equilibrium);
  EXPECT_FALSE(v.has_backbone);
  EXPECT_FALSE(v.find("backbone_fraction")->ok);
  EXPECT_EQ(v.find("backbone_fraction")->value, 0.0);
  EXPECT_FALSE(v.find("Z_nonrattler")->ok);
}

// Even with no force and no torque left, all rattlers is no equilibrium:
// exactly the two backbone criteria fail.
TEST(Verdict, AllRattlersIsNeverAtEquilibrium) {
  const System s = testing::gas_system(20, 3, 0.1, 1, kFrictionless);
  PackingMeasures m;
  m.coordination.contacts = 3;
  m.coordination.rattlers = s.size();
  const EquilibriumVerdict v = equilibrium_verdict(s, m, std::nullopt, kDefaults);
  EXPECT_FALSE(v.at_equilibrium);
  EXPECT_EQ(failed(v), (std::vector<std::string>{"backbone_fraction", "Z_nonrattler"}));
  EXPECT_EQ(v.reasons.size(), 2u);
}

// (d) Z_nonrattler >= Z_iso - 2D / N', Z_iso = 2D frictionless, D + 1
// frictional. For N = 10 grains with 2 rattlers, N' = 8. The isostatic
// count of a periodic frictionless network, N_c = D (N' - 1) + 1, passes.
TEST(Verdict, ZFloorIn2DAnd3D) {
  struct Case {
    int dim;
    bool frictional;
    double floor;
  };
  for (const Case& c : {Case{3, false, 6 - 6.0 / 8}, Case{2, false, 4 - 4.0 / 8}, Case{3, true, 4 - 6.0 / 8},
                        Case{2, true, 3 - 4.0 / 8}}) {
    SCOPED_TRACE(::testing::Message() << c.dim << "D " << (c.frictional ? "frictional" : "frictionless"));
    const ContactLaw law = c.frictional ? ContactLaw::from_material(Material{}) : kFrictionless;
    const System s = testing::gas_system(10, c.dim, 0.05, 1, law);
    PackingMeasures m;
    m.coordination.contacts = 40;
    m.coordination.rattlers = 2;
    auto verdict_at = [&](double z) {
      m.coordination.Z_nonrattler = z;
      return equilibrium_verdict(s, m, std::nullopt, kDefaults);
    };
    const EquilibriumVerdict at_floor = verdict_at(c.floor);
    EXPECT_DOUBLE_EQ(at_floor.find("Z_nonrattler")->limit, c.floor);
    EXPECT_FALSE(at_floor.find("Z_nonrattler")->at_most);
    EXPECT_TRUE(at_floor.at_equilibrium) << at_floor.summary();
    EXPECT_FALSE(verdict_at(c.floor - 1e-9).has_backbone);
    if (!c.frictional) {
      EXPECT_TRUE(verdict_at(2.0 * (c.dim * 7 + 1) / 8).has_backbone);
    }
  }
}

TEST(Verdict, BackboneFractionFloor) {
  const System s = testing::gas_system(10, 3, 0.05, 1, kFrictionless);
  PackingMeasures m;
  m.coordination.contacts = 20;
  m.coordination.Z_nonrattler = 6.0;
  m.coordination.rattlers = 5;  // half: on the floor 0.5
  EXPECT_TRUE(equilibrium_verdict(s, m, std::nullopt, kDefaults).has_backbone);
  m.coordination.rattlers = 6;
  const EquilibriumVerdict v = equilibrium_verdict(s, m, std::nullopt, kDefaults);
  EXPECT_FALSE(v.has_backbone);
  EXPECT_DOUBLE_EQ(v.find("backbone_fraction")->value, 0.4);
  EXPECT_DOUBLE_EQ(v.find("backbone_fraction")->limit, 0.5);
}

// A simple cubic crystal balances by symmetry and is isostatic-plus (Z = 6):
// at equilibrium; the pressure criterion only with a target, against it.
TEST(Verdict, SimpleCubicCrystalIsAtEquilibrium) {
  const System s = testing::simple_cubic(3, kR, 1e-3, kFrictionless);
  const PackingMeasures m = measure_packing(s);
  EXPECT_LT(m.unbalanced_force_ratio, 1e-12);
  const EquilibriumVerdict free = equilibrium_verdict(s, m, std::nullopt, kDefaults);
  EXPECT_TRUE(free.at_equilibrium) << free.summary();
  EXPECT_EQ(free.find("pressure"), nullptr);
  EXPECT_TRUE(equilibrium_verdict(s, m, m.pressure, kDefaults).at_equilibrium);
  const EquilibriumVerdict off = equilibrium_verdict(s, m, 2 * m.pressure, kDefaults);
  EXPECT_FALSE(off.at_equilibrium);
  EXPECT_EQ(failed(off), std::vector<std::string>{"pressure"});
  EXPECT_NEAR(off.find("pressure")->value, 0.5, 1e-12);
}

}  // namespace
}  // namespace granpack

// Distributions, fabric and force chains of small prepared packings:
// the fabric of an isotropic packing is isotropic within the tolerance its
// number of contacts allows, every maximum-force path is connected contact
// by contact and spans the cell (3D and 2D), and a uniaxially compressed
// frictional packing (protocol/uniaxial_compression.h) reaches its axial
// stress with an anisotropic stress and fabric, and its chains span along z.
#include <gtest/gtest.h>

#include <cstdio>

#include "analysis_support.h"
#include "measure/fabric.h"
#include "measure/force_chains.h"
#include "measure/packing_measures.h"
#include "protocol/uniaxial_compression.h"

namespace granpack {
namespace {

const System& isotropic3() {
  static const System s = testing::frictionless_packing(200, 3, 1e5, 2, 1e-6);
  return s;
}
const System& isotropic2() {
  static const System s = testing::frictionless_packing(200, 2, 10.0, 2, 1e-6);
  return s;
}

void expect_paths_connected_and_spanning(const System& s, int axis) {
  const auto contacts = contact_records(s);
  const ForceChains fc = force_chains(s, contacts, {axis, 0.0});
  std::printf("%dD axis %d: %zu of %zu paths from the top layer span\n", s.dim(), axis, fc.spanning.size(), fc.started);
  ASSERT_FALSE(fc.spanning.empty());  // otherwise the checks below are vacuous
  for (const ForceChain& c : fc.spanning) {
    ASSERT_EQ(c.grains.size(), c.contacts.size() + 1);
    const double s0 = s.cell().reduced(s.cell().wrap(s.particles().position[c.grains[0]]))(axis);
    EXPECT_GE(s0, 1.0 - fc.layer_thickness);
    double height = s0;
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      const ContactRecord& r = contacts[c.contacts[k]];
      const bool forward = r.i == c.grains[k] && r.j == c.grains[k + 1];
      ASSERT_TRUE(forward || (r.j == c.grains[k] && r.i == c.grains[k + 1]));
      const double step = s.cell().reduced(forward ? r.branch : Vec3(-r.branch))(axis);
      EXPECT_LT(step, 0.0);  // always downwards
      height += step;
      EXPECT_NEAR(s0 - height, c.descent[k], 1e-12);
    }
    EXPECT_LT(height, fc.layer_thickness);  // in the bottom layer: spans the cell
  }
}

TEST(Microstructure, IsotropicFabric) {
  for (const System* s : {&isotropic3(), &isotropic2()}) {
    const auto contacts = contact_records(*s);
    const Fabric f = fabric_tensor(contacts, s->dim());
    std::printf("%dD: %zu contacts, fabric anisotropy %.3g (tolerance %.3g)\n", s->dim(), contacts.size(), f.anisotropy,
                f.isotropic_within);
    EXPECT_NEAR(f.tensor.trace(), 1.0, 1e-12);
    EXPECT_TRUE(f.isotropic()) << f.anisotropy << " > " << f.isotropic_within;
  }
}

TEST(Microstructure, ContactsPerGrainAt100kPa) {
  // The paper (100 kPa, N = 10000): 3 to 10 contacts, peak at 6. A 200-grain
  // packing at Z_nr ~ 6.1: the most common count of the non-rattlers is
  // 5, 6 or 7 and nobody exceeds 12 (the kissing number).
  const System& s = isotropic3();
  const PackingMeasures m = measure_packing(s);
  const auto& h = m.coordination.contacts_per_grain_histogram;
  std::size_t mode = 4;
  for (std::size_t k = 4; k < h.size(); ++k)
    if (h[k] > h[mode]) mode = k;
  std::printf("contacts per grain:");
  for (std::size_t k = 0; k < h.size(); ++k) std::printf(" %zu:%zu", k, h[k]);
  std::printf("\n");
  EXPECT_GE(mode, 5u);
  EXPECT_LE(mode, 7u);
  EXPECT_LE(h.size(), 13u);
}

TEST(Microstructure, ChainsAreConnectedAndSpan3D) {
  expect_paths_connected_and_spanning(isotropic3(), 2);
  expect_paths_connected_and_spanning(isotropic3(), 0);
}

TEST(Microstructure, ChainsAreConnectedAndSpan2D) { expect_paths_connected_and_spanning(isotropic2(), 1); }

TEST(Microstructure, UniaxialCompressionIsAnisotropic) {
  const Material glass;
  // From a gas, a frictional packing near jamming creeps for millions of
  // damped steps (N = 200 at 1e4 Pa: unbalanced 0.085 after 1e6 steps), so
  // the test starts from a jammed isotropic packing at 1e4 Pa (FIRE,
  // frictionless), switches friction on and compresses it along z to
  // ten times its pressure.
  System s = testing::frictionless_packing(200, 3, 1e4, 4, 1e-4);
  s.set_law(ContactLaw::from_material(glass));
  s.clear_history();
  UniaxialSettings u;
  u.axis = 2;
  u.target_stress = 1e5;
  u.time_step = paper_time_step(0.1, s.particles().min_radius(), glass);
  u.strain_per_step = 5e-5;
  u.damping = {2e-3 / u.time_step, 2e-3 / u.time_step};
  u.force_tolerance = 1e-4;
  u.max_steps = 1000000;
  const UniaxialResult r = compress_uniaxially(s, u);
  const auto contacts = contact_records(s);
  const Fabric f = fabric_tensor(contacts, 3);
  std::printf("uniaxial: converged %d after %llu steps (%llu increments, %llu undone), strain %.3f, stress diag %.4g %.4g %.4g, unbalanced %.2g, fabric "
              "diag %.3f %.3f %.3f (anisotropy %.3g, tolerance %.3g)\n",
              r.converged, static_cast<unsigned long long>(r.steps), static_cast<unsigned long long>(r.increments),
              static_cast<unsigned long long>(r.rejected_increments), r.axial_strain, r.stress(0, 0), r.stress(1, 1),
              r.stress(2, 2), r.unbalanced_force_ratio, f.tensor(0, 0), f.tensor(1, 1), f.tensor(2, 2), f.anisotropy,
              f.isotropic_within);
  ASSERT_TRUE(r.converged);
  // The first relaxed state at or above the target, within the overshoot
  // factor, then balanced at fixed cell (which may relax it a little).
  EXPECT_GT(r.stress(2, 2), 0.5 * u.target_stress);
  EXPECT_LT(r.stress(2, 2), u.overshoot_factor * u.target_stress);
  // The lateral stresses come only from contacts tilted sideways: well
  // below the axial one. The contact normals lean towards the axis (each
  // diagonal entry of F has a statistical error of about
  // sqrt((1/5 - 1/9) / N_c) = 0.015 here, below the differences measured).
  EXPECT_LT(r.stress(0, 0), 0.9 * r.stress(2, 2));
  EXPECT_LT(r.stress(1, 1), 0.9 * r.stress(2, 2));
  EXPECT_GT(f.tensor(2, 2), f.tensor(0, 0));
  EXPECT_GT(f.tensor(2, 2), f.tensor(1, 1));
  expect_paths_connected_and_spanning(s, 2);
}

}  // namespace
}  // namespace granpack

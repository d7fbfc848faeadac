// Preparation (docs/preparation.md): jammed packings from a random gas reach
// the coordination and packing fraction the paper reports, hold the target
// pressure, and the protocols agree. Small N keeps `make check` fast; the
// bounds allow for the finite-size scatter of N ~ 500.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>

#include "dynamics/time_step.h"
#include "measure/packing_measures.h"
#include "workflow/model_system.h"
#include "workflow/prepare_job.h"
#include "measure/structure.h"
#include "protocol/preparation.h"
#include "test_support.h"

namespace granpack {
namespace {

System gas(std::size_t n, int dim, std::uint64_t seed, const ContactLaw& law) {
  return testing::dilute_gas_system(n, dim, seed, law);
}

PreparationSettings settings(const System& s, double p, Relaxer relaxer) {
  PreparationSettings ps;
  ps.target_pressure = p;
  ps.relaxer = relaxer;
  ps.time_step = paper_time_step(0.1, s.particles().min_radius(), Material{});
  ps.compression_rate = 1e-5 / ps.time_step;
  ps.damping = {2e-3 / ps.time_step, 2e-3 / ps.time_step};
  return ps;
}

struct Prepared {
  PreparationResult result;
  PackingMeasures measures;
};

Prepared prepare(System& s, const PreparationSettings& ps) {
  Prepared out{prepare_packing(s, ps), {}};
  out.measures = measure_packing(s);
  return out;
}

TEST(Prepare, Frictionless3DJamsNearIsostaticityAndHoldsThePressure) {
  System s = gas(500, 3, 1, ContactLaw::frictionless(Material{}));
  const PreparationSettings ps = settings(s, 1e4, Relaxer::Fire);
  const Prepared low = prepare(s, ps);
  ASSERT_TRUE(low.result.converged) << low.result.diagnosis;
  // The servo's own criteria, measured independently on the final state.
  EXPECT_LT(std::abs(low.measures.pressure - 1e4) / 1e4, ps.pressure_tolerance);
  EXPECT_LT(low.measures.unbalanced_force_ratio, ps.force_tolerance);
  EXPECT_GE(low.measures.coordination.Z_nonrattler, 6.0);
  EXPECT_LE(low.measures.coordination.Z_nonrattler, 6.6);
  EXPECT_GE(low.measures.packing_fraction, 0.62);
  EXPECT_LE(low.measures.packing_fraction, 0.66);

  // Z rises with p (Fig. 3a): continue compressing the same packing.
  double previous = low.measures.coordination.Z_nonrattler;
  for (double p : {1e5, 1e6, 1e7}) {
    const Prepared next = prepare(s, settings(s, p, Relaxer::Fire));
    ASSERT_TRUE(next.result.converged) << next.result.diagnosis;
    EXPECT_GT(next.measures.coordination.Z_nonrattler, previous) << "at p = " << p;
    previous = next.measures.coordination.Z_nonrattler;
  }
}

TEST(Prepare, Frictionless2DJamsNearIsostaticity) {
  // 2D pressure is a force per length: 10 N/m is 50 kPa times a grain diameter.
  System s = gas(500, 2, 1, ContactLaw::frictionless(Material{}));
  const Prepared r = prepare(s, settings(s, 10.0, Relaxer::Fire));
  ASSERT_TRUE(r.result.converged) << r.result.diagnosis;
  EXPECT_GE(r.measures.coordination.Z_nonrattler, 4.0);
  EXPECT_LE(r.measures.coordination.Z_nonrattler, 4.5);
  // Discs of radius ratio 1.1 order partly, above random close packing
  // (~0.84): the enthalpy path gives 0.862 for seed 1; 0.87 is well below
  // the hexagonal 0.907.
  EXPECT_GE(r.measures.packing_fraction, 0.81);
  EXPECT_LE(r.measures.packing_fraction, 0.87);
}

TEST(Prepare, TrajectoryShowsTheUnjammedCompressionThenTheJammedState) {
  // The quasi-static compression in relaxed increments (protocol relax).
  System s = gas(300, 3, 2, ContactLaw::frictionless(Material{}));
  PreparationSettings ps = settings(s, 1e5, Relaxer::Fire);
  ps.protocol = PrepProtocol::Relax;
  const Prepared r = prepare(s, ps);
  ASSERT_TRUE(r.result.converged);
  // Relaxed states below jamming carry (almost) no load: point A of Fig. 3a.
  std::size_t unjammed = 0;
  for (const auto& t : r.result.trajectory)
    if (t.stage == "relaxed" && t.phi < 0.6 && t.pressure < 1e-2 * 1e5) ++unjammed;
  EXPECT_GT(unjammed, 3u);
  EXPECT_EQ(r.result.trajectory.back().stage, "final");
}

TEST(Prepare, RelaxProtocolCompressesOnWhereTheFinalRelaxationUnloads) {
  // `granpack prepare --N 300 --p 1e5 --protocol relax --seed S`: for these
  // two seeds the state that first carried p_t was held up by its own
  // unbalanced forces, and relaxed to the force tolerance it lost its load
  // (seed 17 then crawled at p ~ 1e-9 Pa and a force ratio of 1e-1 for
  // millions of steps; seed 28 relaxed to p = 0 and ended unjammed). Stage 1
  // now goes on from the relaxed state: the run converges with p within the
  // protocol's factor 2 of p_t, after a "relaxed" point below p_t / 2 that
  // follows one at or above p_t.
  io::Model model = read_model("", io::ModelOverrides{});
  model.config.finish();
  for (const std::uint64_t seed : {17u, 28u}) {
    PrepareRequest request;
    request.N = 300;
    request.p = 1e5;
    request.protocol = "relax";
    request.seed = seed;
    PreparationPlan plan = plan_preparation(request, model, BlowUpLimits{});
    const PreparationResult r = run_preparation(plan.system, plan.request, plan.settings, plan.record, BlowUpLimits{}, {}).result;
    ASSERT_TRUE(r.converged) << "seed " << seed << ": " << r.diagnosis;
    EXPECT_GE(r.pressure, 0.5 * *request.p) << "seed " << seed;
    EXPECT_LE(r.pressure, 2.0 * *request.p) << "seed " << seed;
    bool loaded = false, unloaded = false;
    for (const TrajectoryPoint& t : r.trajectory) {
      if (t.stage != "relaxed") continue;
      if (t.pressure >= *request.p) loaded = true;
      if (loaded && t.pressure < 0.5 * *request.p) unloaded = true;
    }
    EXPECT_TRUE(unloaded) << "seed " << seed << ": the final relaxation kept its load (the case this test is for)";
  }
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double standard_error(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
}

TEST(Prepare, RelaxAndServoProtocolsGiveTheSameCoordination) {
  // Relax at fixed cell after passing p_t, then servo each seed's gas to the
  // pressure its relaxed packing ended at: same Z(p) within 3 standard errors.
  std::vector<double> z_relax, z_servo;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    System a = gas(300, 3, 10 + seed, ContactLaw::frictionless(Material{}));
    PreparationSettings relax = settings(a, 1e5, Relaxer::Fire);
    relax.protocol = PrepProtocol::Relax;
    const Prepared r = prepare(a, relax);
    ASSERT_TRUE(r.result.converged) << r.result.diagnosis;
    System b = gas(300, 3, 10 + seed, ContactLaw::frictionless(Material{}));
    const Prepared s = prepare(b, settings(b, r.measures.pressure, Relaxer::Fire));
    ASSERT_TRUE(s.result.converged) << s.result.diagnosis;
    z_relax.push_back(r.measures.coordination.Z_nonrattler);
    z_servo.push_back(s.measures.coordination.Z_nonrattler);
  }
  const double se = std::hypot(standard_error(z_relax), standard_error(z_servo));
  EXPECT_LE(std::abs(mean(z_relax) - mean(z_servo)), 3.0 * std::max(se, 1e-3))
      << "relax " << mean(z_relax) << ", servo " << mean(z_servo) << ", se " << se;
}

TEST(Prepare, FrictionLowersCoordinationAndPackingFraction) {
  System frictionless = gas(300, 3, 3, ContactLaw::frictionless(Material{}));
  const Prepared f0 = prepare(frictionless, settings(frictionless, 1e5, Relaxer::Fire));
  ASSERT_TRUE(f0.result.converged);
  System frictional = gas(300, 3, 3, ContactLaw::from_material(Material{}));
  PreparationSettings ps = settings(frictional, 1e5, Relaxer::Damped);
  ps.force_tolerance = 1e-3;  // damped frictional relaxation is slow; Z and phi are settled long before 1e-5
  const Prepared f1 = prepare(frictional, ps);
  ASSERT_TRUE(f1.result.converged) << f1.result.diagnosis;
  EXPECT_LT(f1.measures.coordination.Z_nonrattler, f0.measures.coordination.Z_nonrattler);
  EXPECT_LT(f1.measures.packing_fraction, f0.measures.packing_fraction);
}

}  // namespace
}  // namespace granpack

namespace granpack {
namespace {

// The 2D range (docs/preparation.md "Pressures"): the default grains (the
// 1.4 mixture) prepared at the ends of 2 - 2e4 N/m and a decade below, both
// laws, converge amorphous with every overlap inside the blow-up limit
// (bench/prepare_grid.py measures the grid over seeds and sizes). 300
// grains: the crystal-like fraction of an amorphous 2D packing of 300 to
// 500 grains was measured up to 0.058 (bench/results/2026-12-25-structure.md).
TEST(Prepare, TwoDimensionalDefaultGrainsConvergeAmorphousOverTheRange) {
  io::Model model = read_model("", io::ModelOverrides{});
  model.config.finish();
  for (const char* friction : {"off", "on"})
    for (const double p : {1.0, 2e4}) {
      PrepareRequest request;
      request.N = 300;
      request.dim = 2;
      request.p = p;
      request.friction = friction;
      PreparationPlan plan = plan_preparation(request, model, BlowUpLimits{});
      const PreparationResult r =
          run_preparation(plan.system, plan.request, plan.settings, plan.record, BlowUpLimits{}, {}).result;
      SCOPED_TRACE(fmt::format("friction {} p {} N/m", friction, p));
      ASSERT_TRUE(r.converged) << r.diagnosis;
      const PackingMeasures m = measure_packing(plan.system);
      const Structure st = measure_structure(plan.system, m.coordination.is_rattler);
      EXPECT_FALSE(st.crystalline()) << st.crystal_like_fraction;
      EXPECT_LT(m.max_overlap_ratio, BlowUpLimits{}.max_overlap_ratio);
    }
}

}  // namespace
}  // namespace granpack

// granpack moduli (interface): the documented summary fields (docs/cli.md
// "granpack moduli"), traces.csv, alpha lists keyed by alpha, a packing out of
// equilibrium refused with exit 2 unless --force, and a singular linear
// response reported by its status with null moduli.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/state_file.h"
#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ModuliCli : ::testing::Test {
  static fs::path dir;
  static fs::path packing;
  static void SetUpTestSuite() {
    dir = testing::scratch_dir("moduli_cli");
    const auto r = testing::run_granpack("prepare --N 120 --p 1e6 --relaxer fire --force-tolerance 1e-8 --seed 3 --out '" +
                                             (dir / "prep").string() + "'",
                                         dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    packing = dir / "prep" / "packing.h5";
  }
  static json summary(const fs::path& out) { return json::parse(std::ifstream(out / "summary.json")); }
  static std::string read(const fs::path& file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
};
fs::path ModuliCli::dir, ModuliCli::packing;

TEST_F(ModuliCli, BothMethodsWriteTheDocumentedFields) {
  const fs::path out = dir / "both";
  const auto r = testing::run_granpack("moduli --in '" + packing.string() + "' --alpha 0.5 --method both --strain 1e-6 --out '" +
                                           out.string() + "'",
                                       dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  // Keyed by alpha, also for a single --alpha.
  for (const char* method : {"dynamic", "linear", "relative_difference"}) {
    ASSERT_TRUE(s.contains(method) && s[method].contains("0.5")) << s.dump(1);
    EXPECT_EQ(s[method].size(), 1u) << s[method].dump(1);
  }
  for (const char* method : {"dynamic", "linear"})
    for (const char* key : {"K", "mu", "K_affine", "mu_affine", "K_over_mu", "poisson", "v_p", "v_s"})
      EXPECT_TRUE(s[method]["0.5"][key].is_number()) << method << "." << key << " in " << s[method].dump(1);
  const json &linear = s["linear"]["0.5"], &dynamic = s["dynamic"]["0.5"], &difference = s["relative_difference"]["0.5"];
  EXPECT_EQ(linear["C"].size(), 6u);
  EXPECT_EQ(linear["status"], "ok");
  EXPECT_EQ(dynamic["tests"].size(), 7u);  // 3 uniaxial, 3 simple shears, 1 pure shear
  EXPECT_TRUE(dynamic["converged"].get<bool>());
  // Same packing, same definitions: loose here (a 120-grain packing), tight in test_moduli.
  EXPECT_LT(std::abs(difference["K"].get<double>()), 0.02);
  // Affine: 1e-6 in test_moduli; here a 120-grain packing can hold a contact
  // whose overlap is comparable to d r, where the central difference of
  // Hertz (xi^(3/2)) is not yet linear: measured 2.7e-5 at d = 1e-6 (8e-6 at
  // 1e-7, 2e-6 at 1e-8) on one such packing. Bound 1e-4.
  EXPECT_LT(std::abs(difference["K_affine"].get<double>()), 1e-4);
  const std::string traces = read(out / "traces.csv");
  EXPECT_EQ(traces.rfind("alpha,strain,test,sign,step,time_s,dsigma_xx", 0), 0u) << traces.substr(0, 200);
  EXPECT_NE(traces.find(",simple xy,-1,"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "log.jsonl"));
}

TEST_F(ModuliCli, SeveralAlphasAreKeyedByAlpha) {
  const fs::path out = dir / "alphas";
  const auto r = testing::run_granpack(
      "moduli --in '" + packing.string() + "' --alpha 0,1 --method linear --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  ASSERT_TRUE(s["linear"].contains("0") && s["linear"].contains("1")) << s["linear"].dump(1);
  EXPECT_LT(s["linear"]["0"]["mu"].get<double>(), s["linear"]["1"]["mu"].get<double>());
  EXPECT_FALSE(s.contains("dynamic"));
  EXPECT_FALSE(fs::exists(out / "traces.csv"));
}

TEST_F(ModuliCli, UnbalancedPackingIsRefusedWithoutForce) {
  io::LoadedState state = io::read_state_file(packing);
  auto& x = state.system.particles().position;
  for (std::size_t i = 0; i < x.size(); i += 7) x[i] += 0.02 * state.system.particles().radius[i] * Vec3(1.0, -0.5, 0.3);
  state.system.compute_forces(StepIncrement{});
  const fs::path bad = dir / "unbalanced.h5";
  io::write_state_file(bad, state.system, state.record);

  const fs::path refused = dir / "refused";
  const auto r = testing::run_granpack("moduli --in '" + bad.string() + "' --out '" + refused.string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not at equilibrium"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("force_ratio_fresh_springs"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(refused));

  const fs::path forced = dir / "forced";
  const auto f = testing::run_granpack("moduli --in '" + bad.string() + "' --method linear --force --out '" + forced.string() + "'", dir);
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const json s = summary(forced);
  EXPECT_TRUE(s["forced"].get<bool>());
  const auto past = s["forced_past"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(past.begin(), past.end(), "force_ratio_fresh_springs"), past.end()) << s["forced_past"];
}

// A packing held by friction (tests/data/3d_frictional) is measured with
// its own springs by default: gated by its own force and torque balance,
// which are the ratios prepare reported (forces.json: the same sums on the
// same stored forces, so equal to round-off); its linear (stick) response
// and its strain steps with mu_f raised are two independent routes to the
// same moduli: measured 2e-5 (K) and 8e-4 (mu) apart, bound 1 %. Asked for
// fresh springs it is refused, and the advice names the way that works.
TEST_F(ModuliCli, APackingHeldByFrictionIsMeasuredWithItsOwnSprings) {
  const std::string frictional = std::string(GRANPACK_TEST_DATA) + "/3d_frictional/packing.h5";
  const json prepared = json::parse(std::ifstream(std::string(GRANPACK_TEST_DATA) + "/3d_frictional/forces.json"));
  const fs::path out = dir / "own";
  const auto r = testing::run_granpack("moduli --in '" + frictional + "' --method both --at-own-friction --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  EXPECT_EQ(s["springs"], "own");
  const json& criteria = prepared["equilibrium"]["criteria"];
  EXPECT_NEAR(s["own_springs"]["force_ratio_own_springs"]["value"].get<double>(),
              criteria["force_ratio"]["value"].get<double>(), 1e-12);
  EXPECT_NEAR(s["own_springs"]["torque_ratio_own_springs"]["value"].get<double>(),
              criteria["torque_ratio"]["value"].get<double>(), 1e-12);
  for (const char* m : {"K", "mu"}) EXPECT_LT(std::abs(s["relative_difference"]["1"][m].get<double>()), 1e-2) << m;
  // The second pass at the packing's own mu_f counts the contacts that slid.
  EXPECT_TRUE(s["dynamic_own_friction"]["1"]["tests"][0].contains("mobilised_plus"));
  EXPECT_GT(s["linear"]["1"]["mobilised_contacts"].get<int>(), 0);

  const fs::path fresh = dir / "own_as_fresh";
  const auto f = testing::run_granpack("moduli --in '" + frictional + "' --springs fresh --out '" + fresh.string() + "'", dir);
  EXPECT_EQ(f.exit_code, 2) << f.output;
  EXPECT_NE(f.output.find("force_ratio_fresh_springs"), std::string::npos) << f.output;
  EXPECT_NE(f.output.find("held by friction"), std::string::npos) << f.output;
  EXPECT_NE(f.output.find("--springs own"), std::string::npos) << f.output;
}

// A packing with a residue (FIRE alone to a force ratio of 1e-6: within the
// equilibrium verdict's 1e-5) is polished at fixed cell before its linear
// response, which then answers for a state at rest; summary.json says what
// the polish did. --no-polish measures the packing as given and says so.
// The force ratio after: Newton's tolerance 1e-10 (or the round-off floor,
// far below it at N = 120). p at fixed cell moves by less than the
// residue: measured 5.4e-7 here; bound 5e-6 (10x).
TEST_F(ModuliCli, LinearResponsePolishesAPackingNotAtRest) {
  const fs::path prep = dir / "residue";
  const auto p = testing::run_granpack("prepare --N 120 --p 1e6 --force-tolerance 1e-6 --pressure-tolerance 1e-3 --seed 3 --out '" +
                                           prep.string() + "'",
                                       dir);
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const fs::path polished = dir / "polished", as_given = dir / "as_given";
  const auto r = testing::run_granpack("moduli --in '" + (prep / "packing.h5").string() + "' --method linear --alpha 0 --out '" +
                                           polished.string() + "'",
                                       dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("polished at fixed cell"), std::string::npos) << r.output;
  const json a = summary(polished)["polish"];
  EXPECT_TRUE(a["applied"].get<bool>()) << a.dump(1);
  EXPECT_TRUE(a["converged"].get<bool>()) << a.dump(1);
  EXPECT_GT(a["force_ratio_before"].get<double>(), 1e-10) << a.dump(1);
  EXPECT_LE(a["force_ratio_after"].get<double>(), 1e-10) << a.dump(1);
  EXPECT_LT(std::abs(a["pressure_change"].get<double>()), 5e-6) << a.dump(1);
  EXPECT_LE(summary(polished)["linear"]["0"]["unbalanced_force_ratio"].get<double>(), 1e-9);

  const auto n = testing::run_granpack("moduli --in '" + (prep / "packing.h5").string() +
                                           "' --method linear --alpha 0 --no-polish --out '" + as_given.string() + "'",
                                       dir);
  ASSERT_EQ(n.exit_code, 0) << n.output;
  const json b = summary(as_given)["polish"];
  EXPECT_FALSE(b["applied"].get<bool>()) << b.dump(1);
  EXPECT_EQ(b["skipped"], "--no-polish") << b.dump(1);
  EXPECT_EQ(b["force_ratio_after"].get<double>(), a["force_ratio_before"].get<double>()) << b.dump(1);

  // A packing already at rest (the default preparation ends with the Newton
  // polish at 1e-10) is left as it is.
  const fs::path rest = dir / "rest", at_rest = dir / "at_rest";
  ASSERT_EQ(testing::run_granpack("prepare --N 120 --p 1e6 --seed 3 --out '" + rest.string() + "'", dir).exit_code, 0);
  const auto q = testing::run_granpack("moduli --in '" + (rest / "packing.h5").string() + "' --method linear --out '" +
                                           at_rest.string() + "'",
                                       dir);
  ASSERT_EQ(q.exit_code, 0) << q.output;
  EXPECT_FALSE(summary(at_rest)["polish"]["applied"].get<bool>()) << summary(at_rest)["polish"].dump(1);
  std::printf("polish: force ratio %.3g -> %.3g, p moved %.3g\n", a["force_ratio_before"].get<double>(),
              a["force_ratio_after"].get<double>(), a["pressure_change"].get<double>());
}

TEST_F(ModuliCli, SingularResponseIsReportedNotANumber) {
  // A dilute gas: no rigid network. --force lets it past the equilibrium check.
  System gas = testing::gas_system(60, 3, 0.1, 2, ContactLaw::frictionless(Material{}));
  gas.compute_forces(StepIncrement{});
  io::RunRecord record;
  record.time_step = 1e-9;
  const fs::path file = dir / "gas.h5";
  io::write_state_file(file, gas, record);
  const fs::path out = dir / "gas";
  const auto r = testing::run_granpack("moduli --in '" + file.string() + "' --method linear --force --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  EXPECT_EQ(s["linear"]["1"]["status"], "no_rigid_network");
  EXPECT_TRUE(s["linear"]["1"]["K"].is_null());
  EXPECT_TRUE(s["linear"]["1"]["mu"].is_null());
}

TEST_F(ModuliCli, BadOptionsAreRefused) {
  for (const std::string& args : {std::string("--alpha 1.5"), std::string("--strain -1e-6"), std::string("--method fast")}) {
    const fs::path out = dir / "bad";
    const auto r = testing::run_granpack("moduli --in '" + packing.string() + "' " + args + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace granpack

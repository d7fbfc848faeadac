// One equilibrium verdict on the command line (interface): forces, moduli
// and analyze write the same "equilibrium" object for the same packing;
// non-finite values are null with "ok": false; the pressure criterion comes
// only from a recorded target; moduli and analyze --zeta refuse a packing
// without a rigid backbone (exit 2, naming the criterion, its value and its
// limit) unless --force, and a forced run says what it was let past.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "dynamics/integrator.h"
#include "io/state_file.h"
#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EquilibriumCli : ::testing::Test {
  static fs::path dir, gas, empty;
  // A dilute gas with a few touching pairs (all rattlers) and one without contacts.
  static void SetUpTestSuite() {
    dir = testing::scratch_dir("equilibrium_cli");
    const ContactLaw law = ContactLaw::frictionless(Material{});
    gas = write(testing::gas_system(60, 3, 0.1, 2, law), "gas.h5");
    empty = write(testing::dilute_gas_system(40, 3, 1, law), "empty.h5");
  }
  static fs::path write(System s, const std::string& name, const std::string& protocol = "") {
    prime_forces(s);
    io::RunRecord record;
    record.time_step = 1e-9;
    record.protocol = protocol;
    const fs::path file = dir / name;
    io::write_state_file(file, s, record);
    return file;
  }
  static testing::CommandResult run(const std::string& command, const fs::path& in, const fs::path& out,
                                    const std::string& extra = "") {
    return testing::run_granpack(command + " --in '" + in.string() + "' --out '" + out.string() + "' " + extra, dir);
  }
  static json summary(const fs::path& out) { return json::parse(std::ifstream(out / "summary.json")); }
};
fs::path EquilibriumCli::dir, EquilibriumCli::gas, EquilibriumCli::empty;

TEST_F(EquilibriumCli, ForcesWritesNullForTheInfiniteRatioOfNoContacts) {
  const fs::path out = dir / "forces_empty";
  const auto r = run("forces", empty, out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("NOT at equilibrium"), std::string::npos) << r.output;
  const json s = summary(out);
  EXPECT_TRUE(s["unbalanced_force_ratio"].is_null());
  EXPECT_TRUE(s.contains("torque_ratio"));
  const json& e = s["equilibrium"];
  EXPECT_EQ(e["verdict"], "not at equilibrium");
  EXPECT_FALSE(e["at_equilibrium"].get<bool>());
  EXPECT_FALSE(e["has_backbone"].get<bool>());
  const json& force = e["criteria"]["force_ratio"];
  EXPECT_TRUE(force["value"].is_null()) << force;
  EXPECT_FALSE(force["ok"].get<bool>());
  EXPECT_EQ(force["relation"], "<=");
  EXPECT_EQ(force["limit"], 1e-5);
  EXPECT_EQ(e["criteria"]["backbone_fraction"]["relation"], ">=");
  EXPECT_FALSE(e["criteria"].contains("pressure"));  // no recorded target
  EXPECT_FALSE(e["criteria"].contains("torque_ratio"));  // frictionless
  EXPECT_EQ(e["reasons"].size(), 3u) << e["reasons"];
}

TEST_F(EquilibriumCli, ForcesModuliAndAnalyzeGiveTheSameVerdict) {
  const fs::path f = dir / "same_forces", m = dir / "same_moduli", a = dir / "same_analyze";
  ASSERT_EQ(run("forces", gas, f).exit_code, 0);
  const auto rm = run("moduli", gas, m, "--method linear --force");
  ASSERT_EQ(rm.exit_code, 0) << rm.output;
  ASSERT_EQ(run("analyze", gas, a).exit_code, 0);
  const json verdict = summary(f)["equilibrium"];
  EXPECT_FALSE(verdict["has_backbone"].get<bool>());
  EXPECT_EQ(summary(m)["equilibrium"], verdict);
  EXPECT_EQ(summary(a)["equilibrium"], verdict);
  EXPECT_FALSE(summary(a).contains("forced"));  // no response measured: nothing to force
}

TEST_F(EquilibriumCli, PressureCriterionOnlyFromARecordedIsotropicTarget) {
  const System s = io::read_state_file(gas).system;
  const auto criteria = [&](const std::string& protocol, const std::string& extra = "") {
    const fs::path in = write(s, "recorded.h5", protocol), out = dir / "recorded";
    fs::remove_all(out);
    const auto r = run("forces", in, out, extra);
    EXPECT_EQ(r.exit_code, 0) << protocol << ": " << r.output;
    return summary(out)["equilibrium"]["criteria"];
  };
  const json servo = criteria(R"({"name":"prepare","protocol":"servo","p_target":1e6})", "--pressure-tolerance 0.25");
  ASSERT_TRUE(servo.contains("pressure")) << servo;
  EXPECT_EQ(servo["pressure"]["limit"], 0.25);
  // uniaxial: p_target is an axial stress; relax: p only ends near p_t.
  EXPECT_FALSE(criteria(R"({"name":"prepare","protocol":"uniaxial","p_target":1e6})").contains("pressure"));
  EXPECT_FALSE(criteria(R"({"name":"prepare","protocol":"relax","p_target":1e6})").contains("pressure"));
  EXPECT_FALSE(criteria(R"({"name":"bench","pressure":1e6})").contains("pressure"));

  for (const std::string& bad : {std::string("not json"), std::string(R"({"name":"prepare","p_target":-1})")}) {
    const fs::path in = write(s, "bad_record.h5", bad), out = dir / "bad_record";
    const auto r = run("forces", in, out);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.output;
    EXPECT_NE(r.output.find("record protocol"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(EquilibriumCli, BadTolerancesAreRefusedNamingTheOption) {
  for (const std::string& option : {std::string("--force-tolerance -1"), std::string("--pressure-tolerance 0"),
                                    std::string("--torque-tolerance nan"), std::string("--backbone-floor 1.5")}) {
    const fs::path out = dir / "bad_tolerance";
    const auto r = run("forces", gas, out, option);
    EXPECT_EQ(r.exit_code, 2) << option << ": " << r.output;
    EXPECT_NE(r.output.find(option.substr(0, option.find(' '))), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << option;
  }
}

TEST_F(EquilibriumCli, ModuliRefusesAPackingWithoutBackboneUnlessForced) {
  const fs::path refused = dir / "moduli_refused";
  const auto r = run("moduli", gas, refused, "--method linear");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not at equilibrium"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("backbone_fraction = 0 (must be >= 0.5, --backbone-floor)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Z_nonrattler = 0 (must be >= 6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(refused));

  const fs::path forced = dir / "moduli_forced";
  const auto f = run("moduli", gas, forced, "--method linear --force");
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const json s = summary(forced);
  EXPECT_TRUE(s["forced"].get<bool>());
  const auto past = s["forced_past"].get<std::vector<std::string>>();
  for (const char* name : {"backbone_fraction", "Z_nonrattler"})
    EXPECT_NE(std::find(past.begin(), past.end(), name), past.end()) << name << " in " << s["forced_past"];
  EXPECT_EQ(s["fresh_springs"]["limit"], 1e-4);  // --max-unbalanced
  EXPECT_EQ(s["linear"]["1"]["status"], "no_rigid_network");
}

TEST_F(EquilibriumCli, AnalyzeZetaRefusesAPackingWithoutBackboneUnlessForced) {
  const fs::path refused = dir / "analyze_refused";
  const auto r = run("analyze", gas, refused, "--zeta");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("backbone_fraction = 0"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(refused));
  // Let past, the linear response of a gas has no rigid network: a physics failure.
  const auto f = run("analyze", gas, dir / "analyze_forced", "--zeta --force");
  EXPECT_EQ(f.exit_code, 1) << f.output;
}

}  // namespace
}  // namespace granpack

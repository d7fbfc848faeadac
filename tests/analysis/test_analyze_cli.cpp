// granpack analyze (interface): the fields and files of the contract
// (summary.json, contacts_per_grain.csv, force_distribution.csv, zeta.csv,
// the chain files), mu_full equal to the moduli command's linear mu on the
// same packing, and bad input (missing file, bad axis, bad alpha, an axis
// the packing lacks) refused with exit 2 and no output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct AnalyzeCli : ::testing::Test {
  static fs::path dir, packing3, packing2;
  static void SetUpTestSuite() {
    dir = testing::scratch_dir("analyze_cli");
    for (const auto& [out, args] : {std::pair{"prep3", "--N 150 --p 1e5"}, std::pair{"prep2", "--N 120 --dim 2 --p 10"}}) {
      const auto r = testing::run_granpack(std::string("prepare ") + args + " --relaxer fire --force-tolerance 1e-10 --seed 3 --out '" +
                                               (dir / out).string() + "'",
                                           dir);
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    packing3 = dir / "prep3" / "packing.h5";
    packing2 = dir / "prep2" / "packing.h5";
  }
  static json summary(const fs::path& out) { return json::parse(std::ifstream(out / "summary.json")); }
  static std::vector<std::string> lines(const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
  }
};
fs::path AnalyzeCli::dir, AnalyzeCli::packing3, AnalyzeCli::packing2;

TEST_F(AnalyzeCli, WritesTheContractFields) {
  const fs::path out = dir / "full";
  const auto r = testing::run_granpack("analyze --in '" + packing3.string() + "' --zeta --chains --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  for (const char* key : {"N", "dim", "p", "Z", "Z_nonrattler", "contacts_per_grain", "force_distribution", "fabric", "zeta", "chains"})
    EXPECT_TRUE(s.contains(key)) << key;
  EXPECT_EQ(s["contacts_per_grain"]["k"].size(), s["contacts_per_grain"]["count"].size());
  EXPECT_EQ(s["force_distribution"]["f_over_mean"].size(), s["force_distribution"]["P"].size());
  EXPECT_EQ(s["fabric"]["tensor"].size(), 3u);
  for (const char* key : {"anisotropy", "isotropic_within"}) EXPECT_TRUE(s["fabric"][key].is_number()) << key;
  const std::string transition = s["zeta"]["transition"];
  EXPECT_TRUE(transition == "continuous" || transition == "percolation-like") << transition;
  EXPECT_TRUE(s["chains"]["paths"].is_number());
  EXPECT_LE(s["chains"]["spanning"].get<int>(), s["chains"]["paths"].get<int>());
  for (const char* f : {"contacts_per_grain.csv", "force_distribution.csv", "zeta.csv", "chains.vtk", "chains.dump", "chains.data",
                        "chains.png", "network.vtk", "network.png"})
    EXPECT_TRUE(fs::exists(out / f) && fs::file_size(out / f) > 0) << f;
  EXPECT_EQ(lines(out / "contacts_per_grain.csv").at(0), "k,count");
  EXPECT_EQ(lines(out / "force_distribution.csv").at(0), "f_over_mean,P");
  const auto zeta = lines(out / "zeta.csv");
  EXPECT_EQ(zeta.at(0).rfind("zeta_over_mean_f,Z,mu", 0), 0u);
  EXPECT_EQ(zeta.at(1).rfind("0,0,0,", 0), 0u) << zeta.at(1);  // zeta = 0: no contact, Z = 0, mu = 0
}

TEST_F(AnalyzeCli, FullZetaNetworkIsTheModuliCommandsShearModulus) {
  const fs::path a = dir / "zeta", m = dir / "moduli";
  ASSERT_EQ(testing::run_granpack("analyze --in '" + packing3.string() + "' --zeta --alpha 1 --out '" + a.string() + "'", dir).exit_code, 0);
  const auto r = testing::run_granpack("moduli --in '" + packing3.string() + "' --method linear --alpha 1 --out '" + m.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double mu_zeta = summary(a)["zeta"]["mu_full"], mu = summary(m)["linear"]["1"]["mu"];
  // Same linear response, summed contact by contact: round-off and the
  // unbalanced-force term of a packing balanced to 1e-10 (contact_moduli.h).
  EXPECT_NEAR(mu_zeta, mu, 1e-8 * std::abs(mu));
}

TEST_F(AnalyzeCli, TwoDimensionalChainsRunAlongY) {
  const fs::path out = dir / "two";
  const auto r = testing::run_granpack("analyze --in '" + packing2.string() + "' --chains --zeta --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(summary(out)["chains"]["axis"], "y");
  EXPECT_EQ(summary(out)["dim"], 2);
}

TEST_F(AnalyzeCli, BadInputExitsTwoAndWritesNothing) {
  const std::pair<std::string, std::string> cases[] = {
      {"--in '" + (dir / "missing.h5").string() + "'", "missing.h5"},
      {"--in '" + packing3.string() + "' --chains --chain-axis w", "--chain-axis"},
      {"--in '" + packing3.string() + "' --zeta --alpha 2", "--alpha"},
      {"--in '" + packing3.string() + "' --zeta --strain -1", "--strain"},
      {"--in '" + packing2.string() + "' --chains --chain-axis z", "--chain-axis"},
  };
  for (const auto& [args, named] : cases) {
    const fs::path out = dir / "refused";
    const auto r = testing::run_granpack("analyze " + args + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST_F(AnalyzeCli, UniaxialPreparationIsJudgedOnItsAxialStressEverywhere) {
  // Fig. 11a's packing: the enthalpy path with a uniaxial cell, frictional.
  // prepare and analyze give the same verdict, with the axial-stress
  // criterion and no pressure criterion (p is not held: the lateral
  // stresses are what the packing carries).
  const fs::path uni = dir / "uni";
  const auto r = testing::run_granpack("prepare --protocol uniaxial --friction on --N 100 --p 1e5 --seed 2 --out '" +
                                           uni.string() + "'",
                                       dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json prepared = summary(uni).at("equilibrium");
  EXPECT_EQ(prepared.at("verdict"), "equilibrium");
  ASSERT_TRUE(prepared.at("criteria").contains("axial_stress"));
  EXPECT_FALSE(prepared.at("criteria").contains("pressure"));
  const fs::path out = dir / "uni_analyzed";
  const auto a = testing::run_granpack("analyze --in '" + (uni / "packing.h5").string() + "' --chains --chain-axis z --out '" +
                                           out.string() + "'",
                                       dir);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const json analyzed = summary(out).at("equilibrium");
  EXPECT_EQ(analyzed.at("verdict"), prepared.at("verdict"));
  EXPECT_TRUE(analyzed.at("criteria").contains("axial_stress")) << analyzed.dump();
  const auto refused = testing::run_granpack("prepare --protocol uniaxial --cell relaxed --N 100 --out '" +
                                                 (dir / "uni_relaxed").string() + "'",
                                             dir);
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--cell relaxed"), std::string::npos) << refused.output;
}

}  // namespace
}  // namespace granpack

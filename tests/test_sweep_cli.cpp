// granpack sweep (interface): a tiny sweep (3D frictionless, 2 pressures x
// 2 seeds, N = 150, FIRE, 2 jobs) writes the table and its runs; runs that
// do not converge are recorded and left out; bad input exits 2 with a
// message naming the key and leaves no output directory.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>

#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_text(path)); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}

TEST(SweepCli, TinySweepWritesTableRunsAndFits) {
  const fs::path scratch = testing::scratch_dir("sweep_tiny");
  const fs::path out = scratch / "sweep";
  const auto r = testing::run_granpack("sweep --pressures 1e5,1e6 --seeds 2 --N 150 --relaxer fire --dims 3 --jobs 2 --out '" +
                                           out.string() + "'",
                                       scratch);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // Every run ran, in its own folder, through prepare.
  for (const char* name : {"3d_off_p1e05_s1", "3d_off_p1e05_s2", "3d_off_p1e06_s1", "3d_off_p1e06_s2"}) {
    const fs::path summary = out / "runs" / name / "summary.json";
    ASSERT_TRUE(fs::exists(summary)) << name << "\n" << r.output;
    const auto j = read_json(summary);
    EXPECT_EQ(j.at("command"), "prepare");
    EXPECT_EQ(j.at("N"), 150);
    EXPECT_TRUE(j.at("converged").get<bool>()) << name;
  }

  const auto runs = lines(read_text(out / "runs.csv"));
  ASSERT_EQ(runs.size(), 5u);
  EXPECT_EQ(runs[0].rfind("name,dim,friction,p_target,seed,exit_code,converged,p,phi,Z,Z_nonrattler,rattler_fraction,", 0), 0u);

  const auto table = lines(read_text(out / "sweep.csv"));
  ASSERT_EQ(table.size(), 3u);
  for (const char* column : {"dim", "friction", "p_target", "converged", "p_mean", "p_se", "phi_mean", "phi_se", "Z_mean",
                             "Z_nonrattler_mean", "Z_nonrattler_se", "rattler_fraction_mean", "unbalanced_force_ratio_mean",
                             "wall_s_mean"})
    EXPECT_NE(table[0].find(column), std::string::npos) << column;
  EXPECT_EQ(table[1].rfind("3,off,100000,2,2,", 0), 0u) << table[1];

  const auto sweep = read_json(out / "sweep.json");
  ASSERT_EQ(sweep.at("rows").size(), 2u);
  double last_z = 0.0;
  for (const auto& row : sweep.at("rows")) {
    EXPECT_EQ(row.at("converged"), 2);
    const double p_target = row.at("p_target");
    // Measured (N = 150, 2 seeds): p within 1.4e-12 of p_t; Z_nr 6.12 and
    // 6.35 (standard errors 0.008, 0.044); phi 0.631 and 0.633 (0.0017).
    // Bounds: p within 10x the preparation's default tolerance 1e-8; Z_nr
    // above the isostatic 6 less an O(1/N) margin, and below 6.8 (the
    // paper's Z(p) gives 6.5 at 1 MPa; 10 standard errors above the
    // measured); phi within about 7 standard errors.
    EXPECT_NEAR(row.at("p").at("mean").get<double>() / p_target, 1.0, 1e-7);
    const double z = row.at("Z_nonrattler").at("mean");
    EXPECT_GT(z, 5.95);
    EXPECT_LT(z, 6.8);
    EXPECT_GT(z, last_z);  // Z rises with p
    last_z = z;
    EXPECT_FALSE(row.at("Z_nonrattler").at("standard_error").is_null());
    const double phi = row.at("phi").at("mean");
    EXPECT_GT(phi, 0.62);
    EXPECT_LT(phi, 0.645);
  }
  // Two pressures: too few for three parameters; the fit says so.
  const auto summary = read_json(out / "summary.json");
  EXPECT_EQ(summary.at("command"), "sweep");
  EXPECT_EQ(summary.at("converged_runs"), 4);
  ASSERT_EQ(summary.at("fits").size(), 1u);
  const auto& fit = summary.at("fits")[0].at("Z_nonrattler");
  EXPECT_FALSE(fit.at("fitted").get<bool>());
  EXPECT_NE(fit.at("note").get<std::string>().find("at least 3"), std::string::npos);
  EXPECT_DOUBLE_EQ(fit.at("paper").at("a").get<double>(), 0.30);
  EXPECT_EQ(sweep.at("settings").at("alpha").size(), 2u);
}

TEST(SweepCli, RunsThatDoNotConvergeAreRecordedAndExcluded) {
  // A budget prepare accepts but that cannot reach equilibrium: every run
  // exits 1; the sweep writes its table anyway and exits 1.
  const fs::path scratch = testing::scratch_dir("sweep_failed");
  const fs::path out = scratch / "sweep";
  const auto r = testing::run_granpack(
      "sweep --pressures 1e5 --seeds 2 --N 150 --relaxer fire --max-steps 2000 --jobs 2 --out '" + out.string() + "'", scratch);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no run of the sweep reached equilibrium"), std::string::npos) << r.output;
  const auto sweep = read_json(out / "sweep.json");
  ASSERT_EQ(sweep.at("rows").size(), 1u);
  EXPECT_EQ(sweep.at("rows")[0].at("runs"), 2);
  EXPECT_EQ(sweep.at("rows")[0].at("converged"), 0);
  EXPECT_TRUE(sweep.at("rows")[0].at("Z").at("mean").is_null());
  ASSERT_EQ(sweep.at("notes").size(), 2u);
  EXPECT_NE(sweep.at("notes")[0].get<std::string>().find("exit 1"), std::string::npos);
  const auto runs = lines(read_text(out / "runs.csv"));
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_NE(runs[1].find(",1,0,"), std::string::npos) << runs[1];  // exit_code 1, converged 0
}

TEST(SweepCli, BadInputExitsTwoAndWritesNothing) {
  const fs::path scratch = testing::scratch_dir("sweep_bad");
  const fs::path out = scratch / "never";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--pressures ''", "--pressures"},
      {"--pressures 1e5,", "--pressures"},
      {"--pressures 1e5,-3", "must be > 0"},
      {"--pressures 1e5,0", "must be > 0"},
      {"--pressures 1e5,abc", "'abc' is not a number"},
      {"--pressures 1e5,1e5", "appears twice"},
      {"--pressures 1e5 --seeds 0", "--seeds 0"},
      {"--pressures 1e5 --dims 4", "--dims"},
      {"--pressures 1e5 --friction maybe", "--friction"},
      {"--pressures 1e5 --alpha 0,2", "--alpha"},
      {"--pressures 1e5 --relaxer verlet", "--relaxer"},
      {"--pressures 1e5 --jobs -1", "--jobs"},
      {"--pressures 1e5 --config /nonexistent/model.toml", "model.toml"},
      {"--pressures 1e5 --N 5 --relaxer fire", "too few grains"},  // rejected by prepare itself
  };
  for (const auto& [arguments, message] : cases) {
    const auto r = testing::run_granpack("sweep " + arguments + " --out '" + out.string() + "'", scratch);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << arguments << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << arguments;
  }
}

}  // namespace
}  // namespace granpack

// workflow/seed_tables.h on a hand-made reproduction directory: two
// converged seeds and one failed run at one pressure, with the files the
// stages write. Every mean and standard error is checked against values
// worked out by hand; a failed run and a missing file contribute nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "test_support.h"
#include "workflow/seed_tables.h"

namespace granpack {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void write(const fs::path& file, const json& j) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << j.dump();
}

json run(const std::string& name, double p, double wall, bool converged) {
  return {{"name", name}, {"p_target", 1e5}, {"p", p}, {"phi", 0.64}, {"Z", 6.0}, {"Z_nonrattler", 6.2},
          {"wall_s", wall}, {"converged", converged}, {"seed", 1}};
}

class SeedTables : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_dir("seed_tables");
    write(dir_ / "sweep3d" / "sweep.json",
          {{"runs", {run("a", 1.0e5, 1.0, true), run("b", 1.2e5, 3.0, true), run("c", 9.9e9, 100.0, false)}}});
    // Contacts per grain: a has grains with 0, 3 and 7 contacts; b with 4 and 9.
    write(dir_ / "sweep3d" / "runs" / "a" / "summary.json", {{"contacts_per_grain_histogram", {5, 0, 0, 2, 0, 0, 0, 1}}});
    write(dir_ / "sweep3d" / "runs" / "b" / "summary.json", {{"contacts_per_grain_histogram", {0, 0, 0, 0, 3, 0, 0, 0, 0, 2}}});
    write(dir_ / "moduli" / "sweep3d" / "a" / "summary.json",
          {{"linear", {{"0", {{"K", 2.0}, {"mu", 1.0}, {"wall_s", 1.0}}}, {"1", {{"K", 4.0}, {"mu_affine", 3.0}, {"wall_s", 3.0}}}}}});
    write(dir_ / "moduli" / "sweep3d" / "b" / "summary.json",
          {{"linear", {{"0", {{"K", 3.0}, {"mu", nullptr}, {"wall_s", 2.0}}}, {"1", {{"K", 6.0}, {"mu_affine", 5.0}, {"wall_s", 2.0}}}}}});
    write(dir_ / "theory" / "sweep3d" / "a" / "emt_alpha1.json", {{"moduli", {{"mu", 2.0}}}});
    write(dir_ / "theory" / "sweep3d" / "a" / "scema_alpha0.json",
          {{"prefactors_of_sqrt_strain", {{"K", 3.0}, {"K_emt", 2.0}, {"mu", 1.0}, {"mu_emt", 4.0}}}});
    write(dir_ / "theory" / "sweep3d" / "a" / "single_particle.json",
          {{"results", json::array({{{"alpha", 0.0}, {"mu", 7.0}}, {{"alpha", 0.5}, {"mu", 8.0}}})}});
    tables_ = seed_tables(dir_);
  }
  const json& quantity(const std::string& name) const {
    return tables_.at("sweep3d").at("by_p_target").at(0).at("quantities").at(name);
  }
  fs::path dir_;
  json tables_;
};

TEST_F(SeedTables, AveragesTheConvergedSeedsOnly) {
  const json& group = tables_.at("sweep3d").at("by_p_target").at(0);
  EXPECT_EQ(group.at("p_target").get<double>(), 1e5);
  EXPECT_EQ(group.at("runs").get<int>(), 2);
  // p: 1.0e5 and 1.2e5, mean 1.1e5, s = sqrt(2) 1e4, SE = s / sqrt(2) = 1e4.
  EXPECT_DOUBLE_EQ(quantity("p").at("mean").get<double>(), 1.1e5);
  EXPECT_NEAR(quantity("p").at("standard_error").get<double>(), 1e4, 1e-9);
  EXPECT_EQ(tables_.at("sweep3d").at("all").at("quantities").at("wall_s").at("mean").get<double>(), 2.0);
}

TEST_F(SeedTables, ReadsEveryFileAndDerivesWhatTheReportShows) {
  EXPECT_EQ(quantity("contacts_per_grain_min").at("mean").get<double>(), 3.5);  // 3 and 4
  EXPECT_EQ(quantity("contacts_per_grain_max").at("mean").get<double>(), 8.0);  // 7 and 9
  EXPECT_EQ(quantity("linear/1/K").at("mean").get<double>(), 5.0);
  EXPECT_EQ(quantity("linear/0/mu").at("n").get<int>(), 1) << "a null is no value";
  EXPECT_TRUE(quantity("linear/0/mu").at("standard_error").is_null()) << "one value has no scatter";
  EXPECT_EQ(quantity("linear/K_alpha0_over_alpha1").at("mean").get<double>(), 0.5);  // 2/4 and 3/6
  EXPECT_EQ(quantity("linear/mean_wall_s").at("mean").get<double>(), 2.0);           // 2 and 2
  EXPECT_EQ(quantity("affine_vs_emt/1").at("mean").get<double>(), 0.5);               // |3 - 2| / 2, packing a only
  EXPECT_EQ(quantity("scema/0/K_change").at("mean").get<double>(), 0.5);              // 3/2 - 1
  EXPECT_EQ(quantity("scema/0/mu_change").at("mean").get<double>(), -0.75);           // 1/4 - 1
  EXPECT_EQ(quantity("single_particle/0.5/mu").at("mean").get<double>(), 8.0);
  EXPECT_FALSE(tables_.contains("sweep2d")) << "a sweep that did not run has no table";
}

}  // namespace
}  // namespace granpack

// `granpack theory ...` (src/cli/cmd_theory.cpp): JSON on stdout, and bad
// values exit 2 naming the parameter. Runs the binary named by
// GRANPACK_BIN (set by ctest); skipped when it is not there.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/integrator.h"
#include "io/state_file.h"
#include "measure/packing_measures.h"
#include "protocol/preparation.h"
#include "test_support.h"

namespace {

using granpack::testing::CommandResult;

CommandResult run(const std::string& args) {
  static const auto dir = granpack::testing::scratch_dir("theory_cli");
  return granpack::testing::run_granpack(args, dir);
}

bool have_binary() {
  const char* bin = std::getenv("GRANPACK_BIN");
  return bin && std::filesystem::exists(bin);
}

}  // namespace

TEST(TheoryCli, EmtPrintsJson) {
  if (!have_binary()) GTEST_SKIP() << "GRANPACK_BIN not built";
  const CommandResult r = run("theory emt --p 1e5 --phi 0.64 --Z 6 --alpha 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["moduli"]["K_over_mu"].get<double>(), 9.0 / 12.6, 1e-13);  // Eq. (17) at nu_g = 0.2
  EXPECT_NEAR(j["moduli"]["poisson"].get<double>(), 0.2 / 8.8, 1e-13);     // Eq. (18)
}

TEST(TheoryCli, BadInputExitsTwoNamingTheParameter) {
  if (!have_binary()) GTEST_SKIP() << "GRANPACK_BIN not built";
  const std::pair<const char*, const char*> cases[] = {
      {"theory emt --p -1", "p = -1"},
      {"theory emt --phi 1.5", "phi = 1.5"},
      {"theory emt --phi 0", "phi = 0"},
      {"theory emt --Z 0", "Z = 0"},
      {"theory emt --nu-g 0.5", "nu_g = 0.5"},
      {"theory emt --nu-g -1.5", "nu_g = -1.5"},
      {"theory scema --p -2", "p = -2"},
      {"theory scema --contacts-per-grain 6:1 --phi 2", "phi = 2"},
      {"theory scema --contacts-per-grain 6-1", "--contacts-per-grain"},
      {"theory gap --Zc 0", "Z_c = 0"},
      {"theory single-particle --Z 0", "Z = 0"},
      {"theory acoustics --K 1e8 --mu 1e8 --phi 1.1", "phi = 1.1"},
  };
  for (const auto& [args, needle] : cases) {
    const CommandResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  }
}

// The solid fraction of the non-rattler grains, summed here from the radii.
double nonrattler_fraction(const granpack::System& s, const granpack::PackingMeasures& m) {
  double solid = 0.0;
  for (std::size_t g = 0; g < s.size(); ++g) {
    const double R = s.particles().radius[g];
    if (!m.coordination.is_rattler[g]) solid += s.dim() == 3 ? 4.0 / 3.0 * M_PI * R * R * R : M_PI * R * R;
  }
  return solid / s.cell().volume();
}

// --in packing.h5: the theories take the dimension, p, the contact density
// (phi and Z of the non-rattlers) and the contacts from a small jammed
// frictionless packing, in 3D and in 2D; a --dim that contradicts the
// packing exits 2.
TEST(TheoryCli, InTakesTheStateFromAPacking) {
  if (!have_binary()) GTEST_SKIP() << "GRANPACK_BIN not built";
  using namespace granpack;
  for (int dim : {3, 2}) {
    System s = granpack::testing::dilute_gas_system(dim == 3 ? 200 : 150, dim, 4, ContactLaw::frictionless(Material{}));
    PreparationSettings ps;
    ps.target_pressure = dim == 3 ? 1e6 : 200.0;
    ps.relaxer = Relaxer::Fire;
    ps.time_step = 2.8e-9;
    ps.compression_rate = 1e-5 / ps.time_step;
    ps.force_tolerance = 1e-4;
    ps.pressure_tolerance = 1e-2;
    ASSERT_TRUE(prepare_packing(s, ps).converged);
    const auto dir = granpack::testing::scratch_dir("theory_in_" + std::to_string(dim));
    const std::string in = " --in '" + (dir / "packing.h5").string() + "'";
    io::write_state_file(dir / "packing.h5", s, io::RunRecord{});
    const PackingMeasures m = measure_packing(s);
    const double phi_nr = nonrattler_fraction(s, m);
    ASSERT_LT(phi_nr, m.packing_fraction);  // the packing has rattlers, so the test tells the two apart

    const CommandResult emt = run("theory emt" + in);
    ASSERT_EQ(emt.exit_code, 0) << emt.output;
    const auto e = nlohmann::json::parse(emt.output);
    EXPECT_EQ(e["dim"].get<int>(), dim);
    EXPECT_DOUBLE_EQ(e["inputs"]["p"].get<double>(), m.pressure);
    EXPECT_DOUBLE_EQ(e["inputs"]["Z"].get<double>(), m.coordination.Z_nonrattler);
    EXPECT_NEAR(e["inputs"]["phi"].get<double>(), phi_nr, 1e-14);
    EXPECT_DOUBLE_EQ(e["packing"]["phi"].get<double>(), m.packing_fraction);

    const CommandResult sp = run("theory single-particle --alpha 0 1" + in);
    ASSERT_EQ(sp.exit_code, 0) << sp.output;
    const auto j = nlohmann::json::parse(sp.output);
    EXPECT_EQ(j["dim"].get<int>(), dim);
    EXPECT_EQ(j["contacts"]["grains_without_rattlers"].get<std::size_t>(), s.size() - m.coordination.rattlers);
    // Relaxation can only lower the moduli (Sec. V).
    for (const auto& row : j["results"]) EXPECT_LE(row["mu"].get<double>(), row["mu_affine"].get<double>() * (1 + 1e-12));

    const CommandResult sc = run("theory scema" + in);
    ASSERT_EQ(sc.exit_code, 0) << sc.output;
    const auto c = nlohmann::json::parse(sc.output);
    EXPECT_EQ(c["dim"].get<int>(), dim);
    EXPECT_NEAR(c["mean_Z"].get<double>(), m.coordination.Z_nonrattler, 1e-9);

    const CommandResult wrong = run("theory emt --dim " + std::to_string(5 - dim) + in);
    EXPECT_EQ(wrong.exit_code, 2) << wrong.output;
    EXPECT_NE(wrong.output.find("--dim"), std::string::npos) << wrong.output;
  }
}

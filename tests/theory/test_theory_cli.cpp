// `granpack theory ...` (src/cli/cmd_theory.cpp): JSON on stdout, and bad
// values exit 2 naming the parameter (issue 5). Runs the binary named by
// GRANPACK_BIN (set by ctest); skipped when it is not there.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace {

struct CliRun {
  int status = -1;
  std::string output;
};

CliRun run(const std::string& args) {
  const char* bin = std::getenv("GRANPACK_BIN");
  CliRun r;
  if (!bin || !std::filesystem::exists(bin)) return r;
  FILE* pipe = popen((std::string(bin) + " " + args + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, pipe)) r.output += buf;
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return r;
}

bool have_binary() {
  const char* bin = std::getenv("GRANPACK_BIN");
  return bin && std::filesystem::exists(bin);
}

}  // namespace

TEST(TheoryCli, EmtPrintsJson) {
  if (!have_binary()) GTEST_SKIP() << "GRANPACK_BIN not built";
  const CliRun r = run("theory emt --p 1e5 --phi 0.64 --Z 6 --alpha 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_NEAR(j["moduli"]["K_over_mu"].get<double>(), 9.0 / 12.6, 1e-13);  // Eq. kovermu at nu_g = 0.2
  EXPECT_NEAR(j["moduli"]["poisson"].get<double>(), 0.2 / 8.8, 1e-13);     // Eq. nu_e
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
    const CliRun r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  }
}

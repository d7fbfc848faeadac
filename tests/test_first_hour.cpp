// What a new user meets first on the command line: each message says what
// was wrong and what works (exit 2 for bad input), defaults are shown, a
// rerun does not mix its log with the last one, and a killed pool does not
// leave its jobs running. One test per rough edge found by trying the
// commands with their defaults.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;

const std::string kData = GRANPACK_TEST_DATA;
const std::string kPacking = kData + "/3d_frictionless/packing.h5";

struct FirstHour : ::testing::Test {
  fs::path dir = testing::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  testing::CommandResult run(const std::string& arguments) { return testing::run_granpack(arguments, dir); }
  static bool has(const testing::CommandResult& r, const std::string& text) { return r.output.find(text) != std::string::npos; }
};

TEST_F(FirstHour, NegativeCountsAreRefusedNotWrapped) {
  for (const std::string& command : std::vector<std::string>{"prepare --N -5 --out a", "sweep --N -3 --pressures 1e5 --out b"}) {
    const auto r = run(command);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r, "need at least one grain")) << command << ": " << r.output;
    EXPECT_FALSE(has(r, "18446744073709551")) << r.output;
  }
}

TEST_F(FirstHour, CountsTakeTheFormOfOtherNumbers) {
  // --N 1e1 is parsed as 10 (and then refused as too few grains, which shows that it was read).
  const auto r = run("prepare --N 1e1 --out a");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r, "--N 10: too few grains")) << r.output;
  const auto half = run("prepare --N 10.5 --out a");
  EXPECT_EQ(half.exit_code, 2);
  EXPECT_TRUE(has(half, "must be a whole number")) << half.output;
}

TEST_F(FirstHour, AcousticsNamesTheMissingModulus) {
  const auto r = run("theory acoustics --K 2e8");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r, "--K needs --mu as well")) << r.output;
  EXPECT_FALSE(has(r, "-1")) << "a placeholder leaked: " << r.output;
}

TEST_F(FirstHour, AnOutThatIsAFileIsRefusedBeforeAnyWork) {
  const fs::path file = dir / "taken";
  std::ofstream(file) << "x";
  for (const std::string& command : std::vector<std::string>{"moduli --method linear", "modes", "analyze", "sound", "forces"}) {
    const auto r = run(command + " --in '" + kPacking + "' --out '" + file.string() + "'");
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_TRUE(has(r, "exists and is not a directory")) << command << ": " << r.output;
    // Refused before the packing was even judged: no verdict line.
    EXPECT_FALSE(has(r, "at equilibrium")) << command << ": " << r.output;
  }
}

TEST_F(FirstHour, ARerunStartsItsLogAnew) {
  const std::string out = (dir / "p").string();
  ASSERT_EQ(run("prepare --N 30 --seed 1 --out '" + out + "'").exit_code, 0);
  const auto lines = [&] {
    std::ifstream in(out + "/log.jsonl");
    std::vector<std::uint64_t> steps;
    for (std::string line; std::getline(in, line);) {
      const auto j = nlohmann::json::parse(line);
      if (j.contains("step")) steps.push_back(j["step"].get<std::uint64_t>());
    }
    return steps;
  };
  const auto first = lines();
  ASSERT_FALSE(first.empty());
  ASSERT_EQ(run("prepare --N 30 --seed 1 --out '" + out + "'").exit_code, 0);
  EXPECT_EQ(lines(), first) << "the second run's log holds the first run's records too";
}

TEST_F(FirstHour, TheProgressLineNamesZWithoutRattlers) {
  // The progress line is written to a terminal only: `script` gives the command one.
  // Where no pseudo-terminal can be made (a chroot without /dev/pts), there is none to test.
  if (std::system("script -qec true /dev/null > /dev/null 2>&1") != 0) GTEST_SKIP() << "script cannot create a pseudo-terminal here";
  const fs::path log = dir / "terminal.log";
  const std::string cmd = fmt::format("script -qec \"'{}' prepare --N 30 --out '{}'\" /dev/null > '{}' 2>&1",
                                      std::getenv("GRANPACK_BIN"), (dir / "p").string(), log.string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(log);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("Z_nr = "), std::string::npos) << text;
  // The progress lines ("prepare: step ..."); the closing line names both Z and Z without rattlers.
  EXPECT_FALSE(std::regex_search(text, std::regex(R"(prepare: step [^\r\n]*, Z = )"))) << text;
}

TEST_F(FirstHour, ParserMessagesSayWhatWorks) {
  const auto units = run("prepare --p 1e5Pa --out a");
  EXPECT_EQ(units.exit_code, 2);
  EXPECT_TRUE(has(units, "values are SI numbers without units")) << units.output;
  EXPECT_TRUE(has(units, "granpack prepare --help")) << units.output;
  const auto typo = run("prepre");
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_TRUE(has(typo, "did you mean prepare?")) << typo.output;
  const auto empty = run("moduli --alpha 0,,1 --in '" + kPacking + "' --out a");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_TRUE(has(empty, "an empty item")) << empty.output;
  const auto jobs = run("sweep --jobs 0 --pressures 1e5 --out a");
  EXPECT_EQ(jobs.exit_code, 2);
  EXPECT_TRUE(has(jobs, "--jobs") && has(jobs, "must be >= 1")) << jobs.output;
  EXPECT_FALSE(fs::exists(dir / "a"));
}

TEST_F(FirstHour, FilesThatAreNotStateFilesGetAdviceThatWorks) {
  const fs::path dump = dir / "p.dump", vtk = dir / "p.vtk", h5 = dir / "back.h5";
  ASSERT_EQ(run("convert --in '" + kPacking + "' --out '" + dump.string() + "'").exit_code, 0);
  ASSERT_EQ(run("convert --in '" + kPacking + "' --out '" + vtk.string() + "'").exit_code, 0);
  const auto r = run("modes --in '" + dump.string() + "' --out m");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(has(r, "granpack convert --in")) << r.output;
  // The advice works: convert, then modes reads it.
  ASSERT_EQ(run("convert --in '" + dump.string() + "' --out '" + h5.string() + "'").exit_code, 0);
  EXPECT_EQ(run("modes --in '" + h5.string() + "' --no-plots --out '" + (dir / "m").string() + "'").exit_code, 0);
  for (const std::string& command : std::vector<std::string>{"moduli", "forces"}) {
    const auto v = run(command + " --in '" + vtk.string() + "' --out v");
    EXPECT_EQ(v.exit_code, 2);
    EXPECT_TRUE(has(v, "granpack writes for viewing (ParaView) but does not read")) << v.output;
  }
  const auto d = run("forces --in '" + dir.string() + "' --out v");
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_TRUE(has(d, "a directory, not a packing file")) << d.output;
}

TEST_F(FirstHour, HelpShowsTheDefaults) {
  const auto prepare = run("prepare --help");
  EXPECT_TRUE(std::regex_search(prepare.output, std::regex(R"(--N INT=10000 )"))) << prepare.output;
  EXPECT_TRUE(std::regex_search(prepare.output, std::regex(R"(--dim INT:\{2,3\}=3 )"))) << prepare.output;
  EXPECT_TRUE(has(prepare, "default 1e5 Pa, in 2D 20 N/m")) << prepare.output;
  const auto moduli = run("moduli --help");
  EXPECT_TRUE(has(moduli, "default dynamic")) << moduli.output;
  EXPECT_TRUE(has(moduli, "granpack.moduli in Python defaults to linear")) << moduli.output;
  EXPECT_TRUE(has(moduli, "(default 1;")) << moduli.output;
  EXPECT_TRUE(has(moduli, "--springs TEXT:{auto,fresh,own}=auto")) << moduli.output;
  EXPECT_TRUE(has(moduli, "(default 1e-6)")) << moduli.output;
  const auto modes = run("modes --help");
  EXPECT_FALSE(has(modes, "{false}")) << modes.output;
}

TEST_F(FirstHour, ATooShortSampleIsToldAShapeThatIsLongEnough) {
  // The cube of the test data is too short; the advice names a shape and a grain count.
  const auto r = run("sound --in '" + kPacking + "' --out s");
  ASSERT_EQ(r.exit_code, 2);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(--N (\d+) --aspect (\d+),1,1)"))) << r.output;
  // The advice works: that shape with those grains passes the length check
  // (the pulse then runs; its speeds are tests/test_sound.cpp's business).
  const std::string out = (dir / "long").string();
  ASSERT_EQ(run("prepare --N " + m[1].str() + " --p 1e6 --aspect " + m[2].str() + ",1,1 --out '" + out + "'").exit_code, 0);
  const auto again =
      run("sound --in '" + out + "/packing.h5' --polarisation longitudinal --no-plots --out '" + (dir / "s").string() + "'");
  EXPECT_FALSE(has(again, "sample too short")) << again.output;
  EXPECT_EQ(again.exit_code, 0) << again.output;
}

TEST_F(FirstHour, SweepRunNamesShareOneForm) {
  const std::string out = (dir / "sw").string();
  const auto r = run("sweep --pressures 1e4,1e5,2.5e5 --seeds 1 --N 30 --out '" + out + "'");
  for (const char* name : {"3d_off_p1e04_s1", "3d_off_p1e05_s1", "3d_off_p2.5e05_s1"})
    EXPECT_TRUE(fs::exists(fs::path(out) / "runs" / name)) << name << ": " << r.output;
}

TEST_F(FirstHour, AGlobalThreadCountIsTheOneBenchTimes) {
  const auto r = run("--threads 1 bench --N 300 --steps 5 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
  ASSERT_EQ(j.at("runs").size(), 1u) << r.output;
  EXPECT_EQ(j.at("runs")[0].at("threads"), "1") << r.output;
}

// kill -9 of a pool (sweep here; reproduce uses the same pool) ends its jobs.
TEST_F(FirstHour, JobsDieWithTheirPool) {
  const std::string out = (dir / "sw").string();
  const std::string cmd = fmt::format("'{}' sweep --pressures 1e5 --seeds 2 --N 3000 --jobs 2 --out '{}' > '{}' 2>&1 & echo $!",
                                      std::getenv("GRANPACK_BIN"), out, (dir / "sweep.log").string());
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  long long pid = 0;
  ASSERT_EQ(fscanf(pipe, "%lld", &pid), 1);
  pclose(pipe);
  const auto jobs_running = [&] {
    // The sweep's jobs are `granpack prepare ... --out OUT/runs/...`.
    // "[-]-out": the pattern, which matches "--out", is not in pgrep's own shell's command line.
    const std::string count = "pgrep -f -- '[-]-out " + out + "/runs/' | wc -l";
    FILE* p = popen(count.c_str(), "r");
    int n = 0;
    if (fscanf(p, "%d", &n) != 1) n = -1;
    pclose(p);
    return n;
  };
  int started = 0;
  for (int k = 0; k < 200 && started < 2; ++k) {  // up to 20 s for both jobs to start
    started = jobs_running();
    usleep(100000);
  }
  ASSERT_EQ(started, 2) << "the sweep's jobs did not start";
  ASSERT_EQ(std::system(("kill -9 " + std::to_string(pid)).c_str()), 0);
  int left = started;
  for (int k = 0; k < 100 && left > 0; ++k) {  // they checkpoint and stop within a second or so; allow 10 s
    usleep(100000);
    left = jobs_running();
  }
  EXPECT_EQ(left, 0) << "jobs of the killed sweep run on as orphans";
  std::system(("pkill -KILL -f -- '[-]-out " + out + "/runs/'").c_str());  // whatever is left, for the next test
}

}  // namespace
}  // namespace granpack

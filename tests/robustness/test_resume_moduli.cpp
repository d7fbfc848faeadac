// granpack moduli --method dynamic survives faults (docs/robustness.md):
// killed with SIGKILL at several steps (in the strain steps of both alphas)
// and continued with --resume, it writes exactly what the uninterrupted run
// writes (summary.json but its wall times, traces.csv, log.jsonl); SIGTERM
// checkpoints and exits 0. A 2D packing of 200 grains (4 strain tests, 8 steps
// per alpha) with a loose relaxation tolerance (1e-2) and alpha 1 and
// 0.5 (alpha 0 relaxes ten times slower) keeps each run to ~40000 steps.
#include <random>

#include "robustness_support.h"

namespace granpack {
namespace {

using nlohmann::json;
using testing::file_text;

std::uint64_t total_steps(const json& dynamic) {
  std::uint64_t n = dynamic.at("settle").at("steps").get<std::uint64_t>();
  for (const auto& t : dynamic.at("tests")) n += t.at("steps").get<std::uint64_t>();
  return n;
}

class ResumeModuli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new std::filesystem::path(testing::scratch_dir("resume_moduli"));
    const auto r = testing::run_granpack("prepare --N 200 --dim 2 --p 10 --relaxer fire --seed 5 --out '" +
                                             (*scratch_ / "packing").string() + "'",
                                         *scratch_);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto ref = testing::run_granpack(arguments(*scratch_ / "reference"), *scratch_);
    ASSERT_EQ(ref.exit_code, 0) << ref.output;
  }
  static void TearDownTestSuite() { delete scratch_; }
  static std::string arguments(const std::filesystem::path& out) {
    return "moduli --in '" + (*scratch_ / "packing" / "packing.h5").string() +
           "' --method dynamic --alpha 1,0.5 --relative-tolerance 1e-2 --checkpoint-every 300 --out '" + out.string() + "'";
  }
  static void expect_same_run(const std::filesystem::path& reference, const std::filesystem::path& run) {
    EXPECT_EQ(testing::without_wall_times(json::parse(file_text(reference / "summary.json"))),
              testing::without_wall_times(json::parse(file_text(run / "summary.json"))));
    EXPECT_EQ(file_text(reference / "traces.csv"), file_text(run / "traces.csv"));
    EXPECT_EQ(file_text(reference / "log.jsonl"), file_text(run / "log.jsonl"));
    EXPECT_FALSE(std::filesystem::exists(run / "checkpoint"));
    testing::expect_no_temporaries(run);
  }
  static std::filesystem::path* scratch_;
};

std::filesystem::path* ResumeModuli::scratch_ = nullptr;

TEST_F(ResumeModuli, KillNineAtRandomStepsThenResumeGivesTheSameResults) {
  const auto reference = *scratch_ / "reference";
  const json summary = json::parse(file_text(reference / "summary.json"));
  const std::uint64_t first = total_steps(summary.at("dynamic").at("1"));
  const std::uint64_t total = first + total_steps(summary.at("dynamic").at("0.5"));

  // One kill in each alpha's run, one drawn anywhere (fixed seed: repeatable).
  std::mt19937_64 draw(7);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  const std::uint64_t kills[] = {static_cast<std::uint64_t>(u(draw) * static_cast<double>(first)),
                                 first + static_cast<std::uint64_t>(u(draw) * static_cast<double>(total - first)),
                                 static_cast<std::uint64_t>(u(draw) * static_cast<double>(total))};
  for (std::size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE(fmt::format("killed after step {} of {}", kills[k], total));
    const auto dir = *scratch_ / fmt::format("killed_{}", k);
    const auto killed = testing::run_killed_at(kills[k], arguments(dir), *scratch_);
    ASSERT_NE(killed.exit_code, 0) << killed.output;
    ASSERT_TRUE(std::filesystem::exists(dir / "checkpoint" / "state.h5"));
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
    const auto resumed = testing::run_granpack("moduli --resume '" + dir.string() + "'", *scratch_);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    expect_same_run(reference, dir);
  }
}

TEST_F(ResumeModuli, SigtermCheckpointsAndExitsZero) {
  const auto dir = *scratch_ / "stopped";
  const std::vector<std::string> argv{"moduli", "--in", (*scratch_ / "packing" / "packing.h5").string(), "--method", "dynamic",
                                      "--alpha", "1,0.5", "--relative-tolerance", "1e-2", "--checkpoint-every", "300", "--out",
                                      dir.string()};
  const pid_t pid = testing::start_granpack(argv, *scratch_ / "stopped.log");
  ASSERT_TRUE(testing::wait_for_file(dir / "checkpoint" / "state.h5", pid, 60.0));
  kill(pid, SIGTERM);
  EXPECT_EQ(testing::wait_exit_code(pid), 0);
  const std::string message = file_text(*scratch_ / "stopped.log");
  EXPECT_NE(message.find("stopped by SIGTERM"), std::string::npos) << message;
  EXPECT_NE(message.find("granpack moduli --resume " + dir.string()), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  const auto resumed = testing::run_granpack("moduli --resume '" + dir.string() + "'", *scratch_);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_same_run(*scratch_ / "reference", dir);
}

}  // namespace
}  // namespace granpack

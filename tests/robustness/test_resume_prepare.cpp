// granpack prepare survives faults (docs/robustness.md): killed with SIGKILL at
// several steps (the GRANPACK_TEST_KILL_AT_STEP hook: deterministic) and
// continued with --resume, it ends in exactly the state of the
// uninterrupted run (packing.h5, trajectory.csv, log.jsonl, summary.json);
// SIGTERM checkpoints and exits 0 with the resume command; a time step far
// too large is caught as a blow-up (exit 1, diagnosis) and the last good
// checkpoint is kept; a spent --max-time exits 1 with the last state and
// keeps the checkpoint. N = 200 keeps each run to a few seconds.
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "io/checkpoint_store.h"
#include "robustness_support.h"

namespace granpack {
namespace {

using testing::file_text;

// Both relaxers: FIRE (the enthalpy stages and the Newton polish) and the damped servo.
struct Case {
  const char* name;
  const char* arguments;
};

const Case kCases[] = {
    {"fire", "prepare --N 200 --p 1e5 --relaxer fire --seed 3 --checkpoint-every 700"},
    // The damped servo needs millions of steps on 200 grains: the budget ends it (exit 1, with
    // packing.h5 and summary.json), which is as deterministic as convergence and covers the servo stage.
    {"damped", "prepare --N 200 --p 1e5 --relaxer damped --seed 4 --checkpoint-every 900 --max-steps 70000"},
};

std::string in_dir(const char* arguments, const std::filesystem::path& dir) {
  return std::string(arguments) + " --out '" + dir.string() + "'";
}

void expect_same_run(const std::filesystem::path& reference, const std::filesystem::path& run) {
  testing::expect_same_state(reference / "packing.h5", run / "packing.h5");
  EXPECT_EQ(file_text(reference / "trajectory.csv"), file_text(run / "trajectory.csv"));
  EXPECT_EQ(file_text(reference / "log.jsonl"), file_text(run / "log.jsonl"));
  testing::expect_same_summary(reference / "summary.json", run / "summary.json");
  EXPECT_FALSE(std::filesystem::exists(run / "checkpoint")) << "a finished run removes its checkpoint";
  testing::expect_no_temporaries(run);
}

class ResumePrepare : public ::testing::TestWithParam<Case> {};

TEST_P(ResumePrepare, KillNineAtRandomStepsThenResumeGivesTheSameBits) {
  const Case c = GetParam();
  const auto scratch = testing::scratch_dir(std::string("resume_prepare_") + c.name);
  const auto reference = scratch / "reference";
  const auto ref = testing::run_granpack(in_dir(c.arguments, reference), scratch);
  ASSERT_TRUE(ref.exit_code == 0 || ref.exit_code == 1) << ref.output;  // 1: budget spent (the damped case)
  ASSERT_TRUE(std::filesystem::exists(reference / "summary.json")) << ref.output;
  // Every step the process takes (rejected trials included): what the kill hook counts.
  const std::uint64_t total = nlohmann::json::parse(file_text(reference / "summary.json")).at("steps");
  ASSERT_GT(total, 3000u) << "the run must be long enough to be killed in several stages";

  // Three kill moments drawn over the run (fixed seed: the test is repeatable).
  std::mt19937_64 draw(11);
  for (int k = 0; k < 3; ++k) {
    const auto step = static_cast<std::uint64_t>((0.1 + 0.8 * (k + std::uniform_real_distribution<double>(0, 1)(draw)) / 3.0) *
                                                 static_cast<double>(total));
    const auto dir = scratch / fmt::format("killed_{}", k);
    const auto killed = testing::run_killed_at(step, in_dir(c.arguments, dir), scratch);
    ASSERT_NE(killed.exit_code, 0) << "killed at step " << step << ": " << killed.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
    ASSERT_TRUE(std::filesystem::exists(dir / "checkpoint" / "state.h5")) << "killed at step " << step;
    const auto resumed = testing::run_granpack("prepare --resume '" + dir.string() + "'", scratch);
    ASSERT_EQ(resumed.exit_code, ref.exit_code) << "killed at step " << step << ": " << resumed.output;
    SCOPED_TRACE(fmt::format("killed at step {} of {}", step, total));
    expect_same_run(reference, dir);
  }
}

INSTANTIATE_TEST_SUITE_P(Relaxers, ResumePrepare, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// Killed inside the Newton polish (between the factorisations of its
// first iteration, in its FIRE fallback, in its second attempt), the run
// resumes at the polish's own checkpoint and ends in the uninterrupted
// run's bits. A FIRE hand-over at a force ratio of 1e-3 makes this
// 200-grain polish need a Levenberg–Marquardt shift at once, stall after
// 3 Newton iterations, fall back to FIRE, and finish in 2 more; a cadence
// of a microsecond makes every safe point a checkpoint, so each kill finds
// one at the moment named. The kill hook counts FIRE steps and Newton
// solves (failed ones included) alike.
TEST(ResumePrepare, KillNineInsideTheNewtonPolishResumesThereWithTheSameBits) {
  const auto scratch = testing::scratch_dir("resume_prepare_polish");
  const char* arguments = "prepare --N 200 --p 1e5 --seed 1 --fire-tolerance 1e-3 --checkpoint-every 0.000001s";
  const auto reference = scratch / "reference";
  const auto ref = testing::run_granpack(in_dir(arguments, reference), scratch);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  // The polish's course from the trajectory: the FIRE steps before each Newton attempt.
  std::vector<std::uint64_t> fire_before;
  std::istringstream rows(file_text(reference / "trajectory.csv"));
  std::string row, previous_stage;
  while (std::getline(rows, row)) {
    const auto comma = row.find(',');
    if (comma == std::string::npos) continue;
    const std::string stage = row.substr(comma + 1, row.find(',', comma + 1) - comma - 1);
    if (stage == "newton" && previous_stage != "newton") fire_before.push_back(std::stoull(row.substr(0, comma)));
    previous_stage = stage;
  }
  ASSERT_EQ(fire_before.size(), 2u) << "the case must fall back to FIRE once";
  const nlohmann::json summary = nlohmann::json::parse(file_text(reference / "summary.json"));
  const std::uint64_t monitored = summary.at("steps").get<std::uint64_t>() + summary.at("newton_solves").get<std::uint64_t>();
  const struct {
    std::uint64_t monitored_step;
    const char* stage;  // where the last checkpoint enters
    bool between_factorisations;  // ... in the first iteration, at a shift raised from 0
  } kills[] = {
      {fire_before[0] + 1, "newton", true},
      // The first attempt's few solves are far fewer than half the fallback's FIRE steps.
      {(fire_before[0] + fire_before[1]) / 2, "polish_fire", false},
      {monitored - 1, "newton", false},
  };
  for (std::size_t k = 0; k < std::size(kills); ++k) {
    const auto dir = scratch / fmt::format("killed_{}", k);
    const auto killed = testing::run_killed_at(kills[k].monitored_step, in_dir(arguments, dir), scratch);
    ASSERT_NE(killed.exit_code, 0) << killed.output;
    const nlohmann::json progress = io::CheckpointStore(dir).read().progress.at("progress");
    EXPECT_EQ(progress.at("stage"), kills[k].stage) << "killed at monitored step " << kills[k].monitored_step;
    if (kills[k].between_factorisations) {
      EXPECT_EQ(progress.at("polish").at("newton").at("iteration"), 0);
      EXPECT_GT(progress.at("polish").at("newton").at("lm_shift").get<double>(), 0.0)
          << "the case's first factorisation must fail (a shift is needed)";
    }
    const auto resumed = testing::run_granpack("prepare --resume '" + dir.string() + "'", scratch);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
    SCOPED_TRACE(fmt::format("killed at monitored step {} ({})", kills[k].monitored_step, kills[k].stage));
    expect_same_run(reference, dir);
  }
}

TEST(ResumePrepare, SigtermCheckpointsExitsZeroAndTheResumedRunIsTheSame) {
  const auto scratch = testing::scratch_dir("resume_prepare_sigterm");
  const auto reference = scratch / "reference", dir = scratch / "stopped";
  // 500 grains: about 1 s on this machine, 17,400 steps, so that the signal
  // comes well before the end (200 grains ran in 0.3 s and finished first).
  const char* args = "prepare --N 500 --p 1e5 --relaxer fire --seed 3 --checkpoint-every 700";
  ASSERT_EQ(testing::run_granpack(in_dir(args, reference), scratch).exit_code, 0);

  // Stop it once it is under way (its first checkpoint exists), at whatever step that is.
  std::vector<std::string> argv{"prepare", "--N", "500", "--p", "1e5", "--relaxer", "fire", "--seed", "3",
                                "--checkpoint-every", "700", "--out", dir.string()};
  const pid_t pid = testing::start_granpack(argv, scratch / "stopped.log");
  ASSERT_TRUE(testing::wait_for_file(dir / "checkpoint" / "state.h5", pid, 60.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  kill(pid, SIGTERM);
  EXPECT_EQ(testing::wait_exit_code(pid), 0);
  const std::string message = file_text(scratch / "stopped.log");
  EXPECT_NE(message.find("stopped by SIGTERM"), std::string::npos) << message;
  EXPECT_NE(message.find("granpack prepare --resume " + dir.string()), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json")) << "it must stop before the end: " << message;

  // --resume takes no other option, and continues to the same bits.
  const auto mixed = testing::run_granpack("prepare --resume '" + dir.string() + "' --N 300", scratch);
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_NE(mixed.output.find("--N with --resume"), std::string::npos) << mixed.output;
  const auto resumed = testing::run_granpack("prepare --resume '" + dir.string() + "'", scratch);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_same_run(reference, dir);
}

TEST(ResumePrepare, ResumeWithoutCheckpointIsRefused) {
  const auto scratch = testing::scratch_dir("resume_prepare_missing");
  const auto r = testing::run_granpack("prepare --resume '" + (scratch / "nothing").string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no checkpoint"), std::string::npos) << r.output;
  const auto bad = testing::run_granpack("prepare --N 200 --checkpoint-every 5h --out '" + (scratch / "x").string() + "'", scratch);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--checkpoint-every '5h'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(scratch / "x")) << "bad input leaves nothing behind";
}

TEST(ResumePrepare, SpentWallBudgetExitsOneWithTheLastStateAndKeepsTheCheckpoint) {
  const auto scratch = testing::scratch_dir("wall_budget_prepare");
  const auto dir = scratch / "run";
  const auto r = testing::run_granpack("prepare --N 2000 --p 1e5 --seed 1 --max-time 0.5 --out '" + dir.string() + "'", scratch);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("wall-time budget --max-time 0.5 s spent"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "checkpoint" / "state.h5")) << "the run can be continued";
  EXPECT_TRUE(std::filesystem::exists(dir / "packing.h5"));
  std::ifstream summary(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(summary);
  EXPECT_FALSE(s.at("converged").get<bool>());
  EXPECT_FALSE(s.at("equilibrium").at("at_equilibrium").get<bool>());
}

TEST(BlowUp, TooLargeTimeStepExitsOneWithDiagnosisAndKeepsTheLastGoodCheckpoint) {
  const auto scratch = testing::scratch_dir("blow_up_prepare");
  const auto dir = scratch / "run";
  // The model's dt is 0.1 R_min (rho/mu)^(1/2), about 1.5e-8 s for these grains; 9e-7 s puts dt*omega
  // near 10 once contacts carry load, far beyond velocity Verlet's stability limit of 2. The damped
  // dynamics (FIRE caps its own step at the safe one, dynamics/enthalpy_fire.h).
  const auto r = testing::run_granpack("prepare --N 200 --p 1e5 --seed 3 --relaxer damped --time-step 9e-7 "
                                       "--checkpoint-every 200 --out '" +
                                           dir.string() + "'",
                                       scratch);
  ASSERT_EQ(r.exit_code, 1) << r.output;
  for (const char* part : {"blow-up at step", "grains id", "a safe dt is <=", "last good checkpoint is kept"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part << " in: " << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "packing.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  // The kept checkpoint is readable and sane: finite (the reader refuses non-finite values), and
  // its overlaps are within the limit.
  const io::LoadedState kept = io::read_state_file(dir / "checkpoint" / "state.h5");
  EXPECT_GT(kept.system.step, 0u);
  testing::expect_no_temporaries(dir);
}

}  // namespace
}  // namespace granpack

// granpack sweep --resume (docs/robustness.md): a sweep stopped by SIGTERM
// while its second run is under way (the run checkpoints and exits 0, the
// sweep passes the signal on) continues: the finished run is kept, the stopped
// one resumes from its checkpoint, and every packing and the fits equal those
// of an uninterrupted sweep.
#include "robustness_support.h"

namespace granpack {
namespace {

using nlohmann::json;
using testing::file_text;

const char* kRuns[] = {"3d_off_p1e05_s1", "3d_off_p1e05_s2"};

TEST(ResumeSweep, StoppedSweepResumesToTheSameResults) {
  const auto scratch = testing::scratch_dir("resume_sweep");
  const auto reference = scratch / "reference", dir = scratch / "stopped";
  const std::string args = "--pressures 1e5 --seeds 2 --N 150 --relaxer fire --jobs 1";
  const auto ref = testing::run_granpack("sweep " + args + " --out '" + reference.string() + "'", scratch);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;

  const std::vector<std::string> argv{"sweep", "--pressures", "1e5", "--seeds", "2", "--N", "150", "--relaxer", "fire",
                                      "--jobs", "1", "--out", dir.string()};
  const pid_t pid = testing::start_granpack(argv, scratch / "stopped.log");
  // Stop once the second run has written its first checkpoint (the first run has finished then).
  ASSERT_TRUE(testing::wait_for_file(dir / "runs" / kRuns[1] / "checkpoint" / "state.h5", pid, 60.0));
  kill(pid, SIGTERM);
  testing::wait_exit_code(pid);
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir / "runs" / kRuns[0] / "summary.json"));

  const auto bad = testing::run_granpack("sweep --resume '" + dir.string() + "' --seeds 3", scratch);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  const auto resumed = testing::run_granpack("sweep --resume '" + dir.string() + "'", scratch);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(1 finished before)"), std::string::npos) << resumed.output;
  for (const char* run : kRuns) {
    SCOPED_TRACE(run);
    testing::expect_same_state(reference / "runs" / run / "packing.h5", dir / "runs" / run / "packing.h5");
    EXPECT_EQ(file_text(reference / "runs" / run / "trajectory.csv"), file_text(dir / "runs" / run / "trajectory.csv"));
  }
  EXPECT_EQ(json::parse(file_text(reference / "summary.json")).at("fits"), json::parse(file_text(dir / "summary.json")).at("fits"));
  testing::expect_no_temporaries(dir);
}

}  // namespace
}  // namespace granpack

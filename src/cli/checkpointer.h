// Checkpoints and blow-up detection for the long commands (prepare, moduli
// --method dynamic; docs/robustness.md). RunCheckpointer is the
// CheckpointSink the protocols write to: at the cadence of
// --checkpoint-every (steps, or wall time: "300s", "5min"; default 5 min)
// and as soon as SIGINT/SIGTERM arrived, it checks the state (StepMonitor:
// a checkpoint never holds a blown-up state), writes DIR/checkpoint/
// (io/checkpoint_store.h) with the command's options beside the protocol's
// progress, and after a signal stops the run with RunInterrupted.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>
#include <string>

#include "io/checkpoint_store.h"
#include "workflow/blow_up_limits.h"
#include "workflow/wall_budget.h"
#include "io/checkpoint_sink.h"

namespace granpack::cli {

struct CheckpointCadence {
  std::uint64_t steps = 0;  // > 0: every so many steps
  double seconds = 300.0;   // else: every so many seconds of wall time
};
CheckpointCadence parse_cadence(const std::string& text);  // InputError naming --checkpoint-every

// --resume, --checkpoint-every, --max-overlap (and the test hook
// GRANPACK_TEST_KILL_AT_STEP) of a long command.
struct RobustnessOptions {
  std::string resume;
  std::string checkpoint_every = "5min";
  double max_overlap = BlowUpLimits{}.max_overlap_ratio;

  void add_to(CLI::App& cmd, const std::string& command);
  BlowUpLimits limits() const;
  // With --resume every other option comes from the checkpoint: refuse them.
  static void refuse_other_options(const CLI::App& cmd);
};

// As a checkpoint stores them (--resume itself is not stored).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RobustnessOptions, checkpoint_every, max_overlap)

class RunCheckpointer : public CheckpointSink {
 public:
  // Before it writes, a checkpoint checks the state with the active blow-up
  // monitor (dynamics/step_monitor.h): a checkpoint never holds a blown-up state.
  RunCheckpointer(const std::filesystem::path& run_dir, const std::string& command, CheckpointCadence cadence,
                  io::RunRecord record, nlohmann::json options);
  // A resumed run: the next checkpoint is one cadence after `system`, and follows `generation`.
  void resumed_at(const System& system, std::uint64_t generation);
  // --max-time: after `seconds` of wall time (from now) the next safe point
  // writes a checkpoint and throws WallBudgetSpent, which keeps it (0: no budget).
  void set_wall_budget(double seconds) { budget_ = WallBudget(seconds); }
  bool due(const System& system) override;
  void write(const System& system, const nlohmann::json& progress, const ExtraStates& extras) override;
  io::CheckpointStore& store() { return store_; }
  std::string resume_command() const;

 private:
  io::CheckpointStore store_;
  std::filesystem::path run_dir_;
  std::string command_;
  CheckpointCadence cadence_;
  io::RunRecord record_;
  nlohmann::json options_;
  bool written_ = false;
  std::uint64_t last_step_ = 0;
  std::chrono::steady_clock::time_point last_time_;
  WallBudget budget_;
};

// The options and progress a command stored in its checkpoint.
struct ResumedRun {
  io::Checkpoint checkpoint;
  nlohmann::json options;
  nlohmann::json progress;
};
ResumedRun read_resumable(const std::filesystem::path& run_dir, const std::string& command);

}  // namespace granpack::cli

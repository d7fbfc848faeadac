#include "cli/checkpointer.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "cli/signals.h"
#include "core/error.h"

namespace granpack::cli {

CheckpointCadence parse_cadence(const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const std::string unit = end ? std::string(end) : "";
  CheckpointCadence c;
  const bool positive = end != text.c_str() && std::isfinite(v) && v > 0.0;
  if (positive && unit.empty() && v == std::floor(v)) {
    c.steps = static_cast<std::uint64_t>(v);
  } else if (positive && (unit == "s" || unit == "min")) {
    c.seconds = unit == "s" ? v : 60.0 * v;
  } else {
    throw InputError(fmt::format("--checkpoint-every '{}': give a number of steps (e.g. 20000) or a wall time "
                                 "(e.g. 300s, 5min), > 0",
                                 text));
  }
  return c;
}

void RobustnessOptions::add_to(CLI::App& cmd, const std::string& command) {
  cmd.add_option("--resume", resume,
                 fmt::format("continue the killed or stopped {} run in this directory from its checkpoint "
                             "(DIR/checkpoint/); takes no other option",
                             command));
  cmd.add_option("--checkpoint-every", checkpoint_every,
                 "checkpoint cadence: steps (e.g. 20000) or wall time (e.g. 300s, 5min); SIGINT/SIGTERM also checkpoint");
  cmd.add_option("--max-overlap", max_overlap,
                 "blow-up detection: stop when a half overlap exceeds this fraction of the smaller radius");
}

BlowUpLimits RobustnessOptions::limits() const { return blow_up_limits(max_overlap); }

void RobustnessOptions::refuse_other_options(const CLI::App& cmd) {
  for (const CLI::Option* o : cmd.get_options())
    if (o->count() > 0 && o->get_name() != "--resume" && o->get_name() != "--help")
      throw InputError(fmt::format("{} with --resume: the run continues with the options stored in its checkpoint; "
                                   "give --resume DIR alone",
                                   o->get_name()));
}

RunCheckpointer::RunCheckpointer(const std::filesystem::path& run_dir, const std::string& command, CheckpointCadence cadence,
                                 io::RunRecord record, nlohmann::json options)
    : store_(run_dir), run_dir_(run_dir), command_(command), cadence_(cadence), record_(std::move(record)),
      options_(std::move(options)), last_time_(std::chrono::steady_clock::now()) {}

void RunCheckpointer::resumed_at(const System& system, std::uint64_t generation) {
  store_.continue_after(generation);
  written_ = true;
  last_step_ = system.step;
  last_time_ = std::chrono::steady_clock::now();
}

bool RunCheckpointer::due(const System& system) {
  if (StopSignals::pending() != 0 || !written_ || budget_.spent()) return true;  // the first safe point: a run can always be resumed
  if (cadence_.steps > 0) return system.step >= last_step_ + cadence_.steps || system.step < last_step_;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_time_).count() >= cadence_.seconds;
}

void RunCheckpointer::write(const System& system, const nlohmann::json& progress, const ExtraStates& extras) {
  if (StepMonitor* monitor = active_step_monitor()) monitor->check_state(system);  // never checkpoint a blown-up state
  store_.write(system, record_, {{"command", command_}, {"options", options_}, {"progress", progress}}, extras);
  written_ = true;
  last_step_ = system.step;
  last_time_ = std::chrono::steady_clock::now();
  if (const int sig = StopSignals::pending(); sig != 0)
    throw RunInterrupted(fmt::format("granpack {}: stopped by {} at step {}; checkpoint written to {}; continue with: {}", command_,
                                     signal_name(sig), system.step, store_.state_path().string(), resume_command()));
  if (budget_.spent())
    throw WallBudgetSpent(fmt::format("{}; checkpoint written to {}; continue with: {}", budget_.spent_message(system.step),
                                      store_.state_path().string(), resume_command()));
}

std::string RunCheckpointer::resume_command() const { return fmt::format("granpack {} --resume {}", command_, run_dir_.string()); }

ResumedRun read_resumable(const std::filesystem::path& run_dir, const std::string& command) {
  io::CheckpointStore store(run_dir);
  if (!store.exists())
    throw InputError(fmt::format("--resume {}: no checkpoint ({} missing): the run finished, or was killed before its "
                                 "first checkpoint; start it again",
                                 run_dir.string(), store.state_path().string()));
  ResumedRun r{store.read(), {}, {}};
  const nlohmann::json& p = r.checkpoint.progress;
  if (!p.contains("command") || p.at("command") != command)
    throw InputError(fmt::format("--resume {}: the checkpoint is of 'granpack {}', not of 'granpack {}'", run_dir.string(),
                                 p.value("command", std::string("?")), command));
  r.options = p.at("options");
  r.progress = p.at("progress");
  return r;
}

}  // namespace granpack::cli

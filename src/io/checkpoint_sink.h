// How a protocol takes part in checkpoints (docs/robustness.md). At its
// safe points (the top of a loop iteration, before anything of that
// iteration has happened) a protocol asks the sink whether a checkpoint is
// due and, if so, hands it the live System and its own progress as JSON
// (stage, loop counters, integrator state, results so far), plus any further
// state it needs (e.g. the accepted state of a compression trial). Resuming
// from that checkpoint re-enters the same iteration with the same state, so
// the continued run is bitwise the uninterrupted one. The sink writes
// atomically and, when a stop (SIGINT/SIGTERM) was requested, throws
// RunInterrupted after writing.
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dynamics/system.h"

namespace granpack {

using ExtraStates = std::vector<std::pair<std::string, const System*>>;

class CheckpointSink {
 public:
  virtual ~CheckpointSink() = default;
  // True when a checkpoint should be written now (cadence reached, or a stop requested).
  virtual bool due(const System& system) = 0;
  virtual void write(const System& system, const nlohmann::json& progress, const ExtraStates& extras) = 0;
};

// Thrown by a sink after it wrote the checkpoint of a stopped run.
class RunInterrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Adds a caller's own context (e.g. the results of finished outer loops)
// to the progress of the protocol it runs: {"context": ..., "protocol": ...}.
class ContextSink : public CheckpointSink {
 public:
  ContextSink(CheckpointSink& inner, std::function<nlohmann::json()> context) : inner_(inner), context_(std::move(context)) {}
  bool due(const System& system) override { return inner_.due(system); }
  void write(const System& system, const nlohmann::json& progress, const ExtraStates& extras) override {
    inner_.write(system, {{"context", context_()}, {"protocol", progress}}, extras);
  }

 private:
  CheckpointSink& inner_;
  std::function<nlohmann::json()> context_;
};

// The usual call at a safe point: `progress` builds the JSON only when needed.
template <class Progress>
void checkpoint_if_due(CheckpointSink* sink, const System& system, Progress&& progress, const ExtraStates& extras = {}) {
  if (sink != nullptr && sink->due(system)) sink->write(system, progress(), extras);
}

}  // namespace granpack

// The wall-time budget of a run (prepare's --max-time; Python's max_time):
// at a safe point after the budget is spent the run stops, keeping its last
// state (and, with checkpoints, the checkpoint: the run can go on with
// --resume). A run without checkpoints keeps its budget through a sink that
// writes nothing (BudgetSink).
#pragma once

#include <chrono>
#include <string>

#include "core/error.h"
#include "io/checkpoint_sink.h"

namespace granpack {

// Thrown at the first safe point after the budget was spent (exit 1).
class WallBudgetSpent : public PhysicsError {
 public:
  using PhysicsError::PhysicsError;
};

class WallBudget {
 public:
  // `seconds` of wall time from now; 0: none.
  explicit WallBudget(double seconds = 0.0) : seconds_(seconds), started_(std::chrono::steady_clock::now()) {}
  bool spent() const;
  double seconds() const { return seconds_; }
  // "wall-time budget --max-time 30 s spent at step 1200" (Python: max_time = 30).
  std::string spent_message(std::uint64_t step) const;

 private:
  double seconds_;
  std::chrono::steady_clock::time_point started_;
};

// A checkpoint sink that keeps a budget and writes no checkpoint.
class BudgetSink : public CheckpointSink {
 public:
  explicit BudgetSink(WallBudget budget) : budget_(budget) {}
  bool due(const System&) override { return budget_.spent(); }
  // Ends the run (WallBudgetSpent) once the budget is spent.
  void write(const System& system, const nlohmann::json&, const ExtraStates&) override;

 private:
  WallBudget budget_;
};

}  // namespace granpack

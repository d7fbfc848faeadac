// SIGINT and SIGTERM for long commands (docs/robustness.md): while a
// StopSignals is alive the handler only records the signal; the run loop
// sees it at its next safe point (io/checkpoint_sink.h), writes a
// checkpoint, prints how to resume and exits 0.
#pragma once

namespace granpack::cli {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  static int pending();  // the signal received, or 0
};

const char* signal_name(int sig);

// What a child of a job pool does with the variable through which the
// pool names itself (io/process_pool.h kParentPidVariable): asks the kernel for
// SIGTERM when its parent dies (a `kill -9` of `reproduce` or `sweep` then
// stops their jobs too, which checkpoint as on any SIGTERM, instead of
// running on as orphans beside a resume), and stops at once where the
// parent is already gone.
void stop_with_parent();

}  // namespace granpack::cli

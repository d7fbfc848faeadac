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

}  // namespace granpack::cli

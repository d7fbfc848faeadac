#include "cli/signals.h"

#include "io/process_pool.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <string>

namespace granpack::cli {

namespace {

volatile std::sig_atomic_t received = 0;
extern "C" void record_signal(int sig) { received = sig; }

struct sigaction old_int{}, old_term{};

}  // namespace

StopSignals::StopSignals() {
  received = 0;
  struct sigaction sa{};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

int StopSignals::pending() { return received; }

const char* signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

void stop_with_parent() {
  const char* parent = std::getenv(io::kParentPidVariable);
  if (parent == nullptr) return;
  const std::string pid = parent;
  unsetenv(io::kParentPidVariable);  // not for this process's own children (a Python executor's jobs among them)
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (std::to_string(getppid()) != pid) std::raise(SIGTERM);  // the parent died before the request
}

}  // namespace granpack::cli

#include "io/process_pool.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <thread>

#include <fmt/format.h>


extern char** environ;

namespace granpack::io {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t interrupted = 0;  // the signal that stopped the pool, or 0
extern "C" void on_signal(int sig) { interrupted = sig; }

// SIGINT and SIGTERM while the pool runs: stop, pass SIGTERM to the
// children, wait for them, then die of the signal as usual.
struct SignalGuard {
  struct sigaction old_int{}, old_term{};
  SignalGuard() {
    interrupted = 0;
    struct sigaction sa{};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: waitpid returns EINTR
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    if (interrupted != 0) std::raise(interrupted);
  }
};

// The parent's environment with the overrides replacing same-named entries.
std::vector<std::string> child_environment(const std::vector<std::string>& overrides) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool replaced = false;
    for (const std::string& o : overrides) replaced = replaced || o.substr(0, o.find('=')) == name;
    if (!replaced) env.push_back(entry);
  }
  env.insert(env.end(), overrides.begin(), overrides.end());
  return env;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Starts one child; returns its pid, or -1 when it could not be started.
pid_t spawn(const PoolSettings& settings, const Job& job, std::vector<std::string>& env) {
  std::vector<std::string> argv{settings.executable.string()};
  argv.insert(argv.end(), job.arguments.begin(), job.arguments.end());
  std::vector<char*> argv_p = pointers(argv), env_p = pointers(env);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv_p[0], &actions, nullptr, argv_p.data(), env_p.data());
  posix_spawn_file_actions_destroy(&actions);
  return status == 0 ? pid : -1;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1;
}

}  // namespace

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const PoolSettings& settings, const JobFinished& on_finish) {
  std::vector<JobOutcome> outcomes(jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) outcomes[k].index = k;
  std::vector<std::string> overrides = settings.environment;
  overrides.push_back(fmt::format("{}={}", kParentPidVariable, getpid()));  // the pool runs in the thread that spawns
  std::vector<std::string> env = child_environment(overrides);
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  const std::size_t slots = settings.slots > 0 ? settings.slots : 1;
  std::size_t next = 0;
  bool stopping = false;
  const SignalGuard guard;
  const auto stop_all = [&] {
    stopping = true;
    for (const auto& r : running) kill(r.first, SIGTERM);
  };
  while (running.size() > 0 || (!stopping && next < jobs.size())) {
    while (!stopping && next < jobs.size() && running.size() < slots) {
      const std::size_t k = next++;
      const pid_t pid = spawn(settings, jobs[k], env);
      if (pid < 0) {
        outcomes[k].exit_code = 127;
        if (on_finish && !on_finish(outcomes[k])) stopping = true;
        continue;
      }
      outcomes[k].started = true;
      running[pid] = {k, Clock::now()};
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (interrupted != 0 && !stopping) stop_all();
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // ECHILD: nothing left to wait for
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const auto [k, t0] = it->second;
    running.erase(it);
    outcomes[k].exit_code = exit_code_of(status);
    outcomes[k].wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!stopping && on_finish && !on_finish(outcomes[k])) stop_all();
  }
  return outcomes;
}

std::filesystem::path find_program(const std::string& name) {
  const auto runnable = [](const std::filesystem::path& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
  };
  if (name.empty()) return {};
  if (name.find('/') != std::string::npos) return runnable(name) ? std::filesystem::absolute(name) : std::filesystem::path();
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate = std::filesystem::path(end > start ? dirs.substr(start, end - start) : ".") / name;
    if (runnable(candidate)) return candidate;
    start = end + 1;
  }
  return {};
}

std::filesystem::path current_executable() {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path("/proc/self/exe") : p;
}

std::size_t available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return static_cast<std::size_t>(n);
  }
  const unsigned n = std::thread::hardware_concurrency();
  return n > 0 ? n : 1;
}

}  // namespace granpack::io

// Helpers of the robustness tests: runs of the granpack binary that are
// killed (by the GRANPACK_TEST_KILL_AT_STEP hook or by a signal), and
// bitwise comparisons of what two runs wrote.
#pragma once

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "io/state_file.h"
#include "test_support.h"

namespace granpack::testing {

inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `granpack <arguments>` with GRANPACK_TEST_KILL_AT_STEP=step: the program
// SIGKILLs itself after that step. Returns the shell's view of the status
// (-1 when it died of a signal).
inline CommandResult run_killed_at(std::uint64_t step, const std::string& arguments, const std::filesystem::path& scratch) {
  setenv("GRANPACK_TEST_KILL_AT_STEP", std::to_string(step).c_str(), 1);
  CommandResult r = run_granpack(arguments, scratch);
  unsetenv("GRANPACK_TEST_KILL_AT_STEP");
  return r;
}

// Starts `granpack <arguments...>` in the background (stdout + stderr into `log`).
inline pid_t start_granpack(const std::vector<std::string>& arguments, const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* out = std::freopen(log.c_str(), "w", stdout);
    if (out == nullptr) _exit(127);
    dup2(STDOUT_FILENO, STDERR_FILENO);
    std::vector<std::string> args{std::getenv("GRANPACK_BIN")};
    args.insert(args.end(), arguments.begin(), arguments.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits until `path` exists (true) or the process ended / timeout (false).
inline bool wait_for_file(const std::filesystem::path& path, pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (std::filesystem::exists(path)) return true;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

inline int wait_exit_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Every bit of two state files that the next step depends on.
inline void expect_same_state(const std::filesystem::path& a_path, const std::filesystem::path& b_path) {
  const io::LoadedState a = io::read_state_file(a_path), b = io::read_state_file(b_path);
  ASSERT_EQ(a.system.size(), b.system.size());
  EXPECT_EQ(a.system.cell().matrix(), b.system.cell().matrix());
  EXPECT_EQ(a.system.particles().id, b.system.particles().id);
  EXPECT_EQ(a.system.particles().position, b.system.particles().position);
  EXPECT_EQ(a.system.particles().velocity, b.system.particles().velocity);
  EXPECT_EQ(a.system.particles().omega, b.system.particles().omega);
  EXPECT_EQ(a.system.particles().force, b.system.particles().force);
  EXPECT_EQ(a.system.particles().torque, b.system.particles().torque);
  EXPECT_EQ(a.system.history(), b.system.history());
  EXPECT_EQ(a.system.step, b.system.step);
  EXPECT_EQ(a.system.time, b.system.time);
  EXPECT_EQ(a.system.neighbor_builds(), b.system.neighbor_builds());
  EXPECT_EQ(a.record.protocol, b.record.protocol);
  EXPECT_EQ(a.record.time_step, b.record.time_step);
}

// summary.json of two runs: every field but the wall time and the resume flag.
inline void expect_same_summary(const std::filesystem::path& a, const std::filesystem::path& b) {
  nlohmann::json ja = nlohmann::json::parse(file_text(a)), jb = nlohmann::json::parse(file_text(b));
  for (auto* j : {&ja, &jb}) {
    j->erase("wall_s");
    j->erase("resumed");
  }
  EXPECT_EQ(ja, jb);
}

// A summary without what differs from run to run (wall times, the resume flag), at every depth.
inline nlohmann::json without_wall_times(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("wall_s");
    j.erase("resumed");
    for (auto& [key, value] : j.items()) value = without_wall_times(value);
  }
  return j;
}

// How close two JSON documents must be (expect_close_json): numbers within
// a relative `tolerance`, those under `residual_keys` (residuals of a
// relaxation and differences, which keep fewer digits) within
// `residual_tolerance`; keys in `added_keys` the older document may lack
// (fields a later version added).
struct Closeness {
  double tolerance = 0.0, residual_tolerance = 0.0;
  std::vector<std::string> residual_keys, added_keys;
};

// For runs that share their physics but not every rounding: a checkpoint
// of an older program carries its time step to the last bit, and a resumed
// run keeps it.
inline void expect_close_json(const nlohmann::json& older, const nlohmann::json& today, const Closeness& c,
                              const std::string& where = "", bool residual = false) {
  const auto listed = [](const std::vector<std::string>& keys, const std::string& key) {
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  };
  if (older.is_number() && today.is_number()) {
    const double a = older.get<double>(), b = today.get<double>();
    const double tolerance = residual ? c.residual_tolerance : c.tolerance;
    EXPECT_LE(std::abs(a - b), tolerance * std::max(std::abs(a), std::abs(b))) << where << ": " << a << " vs " << b;
  } else if (older.is_object() && today.is_object()) {
    for (const auto& [key, value] : today.items()) {
      if (!older.contains(key))
        EXPECT_TRUE(listed(c.added_keys, key)) << where << "/" << key << " missing";
      else
        expect_close_json(older.at(key), value, c, where + "/" + key, residual || listed(c.residual_keys, key));
    }
    for (const auto& [key, value] : older.items()) EXPECT_TRUE(today.contains(key)) << where << "/" << key << " is gone";
  } else if (older.is_array() && today.is_array()) {
    ASSERT_EQ(older.size(), today.size()) << where;
    for (std::size_t i = 0; i < older.size(); ++i)
      expect_close_json(older[i], today[i], c, where + "/" + std::to_string(i), residual);
  } else {
    EXPECT_EQ(older, today) << where;
  }
}

// No temporary file of an atomic write is left in `dir` (recursively).
inline void expect_no_temporaries(const std::filesystem::path& dir) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace granpack::testing

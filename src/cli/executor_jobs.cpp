#include "cli/executor_jobs.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <regex>
#include <sstream>

#include "core/error.h"

extern char** environ;

namespace granpack::cli {

namespace {

// SIGPIPE ignored while this process writes to an executor that may have
// died: the write then fails with EPIPE instead of killing the sweep.
struct IgnoreSigpipe {
  struct sigaction old{};
  IgnoreSigpipe() {
    struct sigaction sa{};
    sa.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &sa, &old);
  }
  ~IgnoreSigpipe() { sigaction(SIGPIPE, &old, nullptr); }
};

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// The server of a Dask executor: python3 -m granpack.sweep --serve URL,
// its stdin and stdout our pipes, its stderr a file (for the message).
struct Server {
  pid_t pid = -1;
  int jobs_fd = -1, outcomes_fd = -1;
  int stderr_fd = -1;  // the server's stderr, read back; its file is unlinked at once, so a killed sweep leaves none
};

Server start_server(const std::string& url) {
#if defined(GRANPACK_PYTHON_PACKAGE_DIR) && defined(GRANPACK_MODULE_PYTHON)
  int to_child[2], from_child[2];
  if (pipe(to_child) != 0 || pipe(from_child) != 0) throw std::runtime_error("--executor: cannot create pipes");
  char name[] = "/tmp/granpack-executor-XXXXXX";
  const int err = mkstemp(name);
  if (err < 0) throw std::runtime_error("--executor: cannot create a temporary file");
  close(err);
  // An installed package's console script (python/granpack/_command.py)
  // names its own interpreter and package directory; a build tree's binary
  // uses the ones it was built with.
  const auto setting = [](const char* variable, const char* built) {
    const char* given = std::getenv(variable);
    return std::string(given && *given ? given : built);
  };
  const std::string python = setting("GRANPACK_MODULE_PYTHON", GRANPACK_MODULE_PYTHON);
  const std::string package_dir = setting("GRANPACK_PYTHON_PACKAGE_DIR", GRANPACK_PYTHON_PACKAGE_DIR);
  std::vector<std::string> args{python, "-m", "granpack.sweep", "--serve", url, "--binary", current_executable().string()};
  std::vector<std::string> env;
  const char* old = std::getenv("PYTHONPATH");
  for (char** e = environ; *e != nullptr; ++e)
    if (std::string(*e).rfind("PYTHONPATH=", 0) != 0) env.emplace_back(*e);
  env.push_back(std::string("PYTHONPATH=") + package_dir + (old ? std::string(":") + old : ""));
  std::vector<char*> argv, envp;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, to_child[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, from_child[1], STDOUT_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, name, O_WRONLY | O_TRUNC, 0600);
  for (int fd : {to_child[0], to_child[1], from_child[0], from_child[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  Server s;
  const int status = posix_spawn(&s.pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(to_child[0]);
  close(from_child[1]);
  if (status == 0) s.stderr_fd = open(name, O_RDONLY);  // the child has opened it for writing (spawn waits for that)
  std::remove(name);
  if (status != 0) {
    close(to_child[1]);
    close(from_child[0]);
    throw InputError(fmt::format("--executor {}: cannot start {} ({})", url, args[0], std::strerror(status)));
  }
  s.jobs_fd = to_child[1];
  s.outcomes_fd = from_child[0];
  return s;
#else
  throw InputError(fmt::format("--executor {}: this build has no Python package (granpack.sweep); build with "
                               "-DGRANPACK_PYTHON_MODULE=ON",
                               url));
#endif
}

// All of an open file, from its start; closes it.
std::string read_all(int fd) {
  std::string text;
  if (fd < 0) return text;
  char chunk[4096];
  ssize_t n = 0;
  off_t at = 0;
  while ((n = ::pread(fd, chunk, sizeof chunk, at)) > 0) {
    text.append(chunk, static_cast<std::size_t>(n));
    at += n;
  }
  close(fd);
  return text;
}

// The server's own message: its last "granpack: error: " line, else its last line.
std::string server_message(const std::string& text) {
  std::istringstream in(text);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("granpack: error: ", 0) == 0) error = line.substr(17);
  }
  return error.empty() ? last : error;
}

std::vector<JobOutcome> run_remotely(const Executor& executor, const std::vector<Job>& jobs, const JobFinished& on_finish) {
  const IgnoreSigpipe ignore;
  Server server;
  if (executor.kind == Executor::Kind::Dask) {
    if (jobs.empty()) return {};
    server = start_server(executor.url);
  } else {
    server.jobs_fd = executor.write_fd;
    server.outcomes_fd = executor.read_fd;
  }
  std::string lines;
  for (std::size_t k = 0; k < jobs.size(); ++k)
    lines += nlohmann::json{{"index", k}, {"arguments", jobs[k].arguments}, {"log", jobs[k].log.string()}}.dump() + "\n";
  lines += "{\"end\": true}\n";
  write_all(server.jobs_fd, lines);  // a server that died shows as the missing outcomes below
  std::vector<JobOutcome> outcomes(jobs.size());
  for (std::size_t k = 0; k < jobs.size(); ++k) outcomes[k].index = k, outcomes[k].exit_code = 127;
  FILE* in = fdopen(server.outcomes_fd, "r");
  std::size_t received = 0;
  bool stopped = false;
  char* buffer = nullptr;
  std::size_t size = 0;
  while (received < jobs.size() && !stopped && getline(&buffer, &size, in) > 0) {
    const nlohmann::json j = nlohmann::json::parse(buffer);
    JobOutcome& o = outcomes.at(j.at("index").get<std::size_t>());
    o.exit_code = j.at("exit_code");
    o.started = j.at("started");
    o.wall_s = j.at("wall_s");
    ++received;
    stopped = !on_finish(o);
  }
  std::free(buffer);
  std::fclose(in);
  close(server.jobs_fd);
  if (server.pid < 0) {
    if (received < jobs.size() && !stopped)
      throw ExecutorLost(fmt::format("--executor: granpack.sweep's executor ended after {} of {} jobs", received, jobs.size()));
    return outcomes;
  }
  if (stopped) kill(server.pid, SIGTERM);
  int status = 0;
  waitpid(server.pid, &status, 0);
  const std::string text = read_all(server.stderr_fd);
  if (received < jobs.size() && !stopped) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code == 2 && received == 0) throw InputError(server_message(text));
    throw ExecutorLost(fmt::format("--executor {}: the executor's server ended after {} of {} jobs (exit {}): {}",
                                   executor.url, received, jobs.size(), code, server_message(text)));
  }
  return outcomes;
}

}  // namespace

Executor parse_executor(const std::string& url) {
  Executor e;
  e.url = url;
  std::smatch m;
  if (url == "local") return e;
  if (std::regex_match(url, m, std::regex(R"(dask://([A-Za-z0-9._-]+|\[[0-9A-Fa-f:]+\]):([0-9]{1,5}))")) &&
      std::stoi(m[2]) > 0 && std::stoi(m[2]) < 65536) {
    e.kind = Executor::Kind::Dask;
    return e;
  }
  if (std::regex_match(url, m, std::regex(R"(pipe:([0-9]+),([0-9]+))"))) {
    e.kind = Executor::Kind::Pipe;
    e.read_fd = std::stoi(m[1]);
    e.write_fd = std::stoi(m[2]);
    if (fcntl(e.read_fd, F_GETFD) < 0 || fcntl(e.write_fd, F_GETFD) < 0)
      throw InputError(fmt::format("--executor {}: no such pipes (this form is granpack.sweep's own)", url));
    return e;
  }
  if (url == "mpi")
    throw InputError("--executor mpi: a sweep runs on MPI as mpirun -n K /usr/bin/python3 -m mpi4py.futures -m "
                     "granpack.sweep [the sweep's options] (docs/python.md)");
  throw InputError(fmt::format("--executor {}: not an executor: use local (the default) or dask://HOST:PORT", url));
}

std::vector<JobOutcome> run_jobs_on(const Executor& executor, const std::vector<Job>& jobs, const PoolSettings& local,
                                    const JobFinished& on_finish) {
  if (executor.kind == Executor::Kind::Local) return run_jobs(jobs, local, on_finish);
  return run_remotely(executor, jobs, on_finish);
}

}  // namespace granpack::cli

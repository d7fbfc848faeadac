// granpack reproduce: the paper's figures and numbers end to end
// (docs/reproduce.md). Runs the stages of workflow/reproduce_plan.h (sweeps, moduli,
// theories, analysis) as child processes of this binary, then
// python/figures.py, which writes DIR/figures/*.png and *.csv,
// DIR/report.md and DIR/report.html from the stages' JSON and CSV.
// Resumable: each finished stage leaves DIR/stages/<id>.json (written
// atomically, "completed": true) and is skipped by a rerun into the same
// DIR (--out DIR or --resume DIR). A stage that ran after one that did not
// finish is not marked completed either, since its jobs may come from that
// stage's outputs (the pulses run through the long packings that
// converged): a resume plans it again. Inside an unfinished stage, jobs whose
// output summary exists are skipped too, and a sweep, prepare or moduli
// job that was interrupted continues with its own --resume
// (reproduce_plan.h continuing_arguments). DIR/summary.json: the scale, every
// stage's status, jobs and wall time. Exit 1 when a stage failed.
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <thread>

#include "cli/commands.h"
#include "cli/executor_jobs.h"
#include "workflow/reproduce_plan.h"
#include "cli/run_output.h"
#include "cli/python_scripts.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/json_values.h"

namespace granpack::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct ReproduceOptions {
  std::string scale, out, resume;  // scale empty: the one DIR was made with, else quick
  std::string executor = "local";  // cli/executor_jobs.h
};

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string duration_text(double s) {
  if (s < 60.0) return fmt::format("{:.0f} s", s);
  return fmt::format("{}m{:02d}s", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
}

// Stage i/n with the jobs (or a sweep's prepare runs) done and an ETA, on
// stderr: rewritten in place on a terminal, a line per change otherwise.
class StageProgress {
 public:
  StageProgress(std::string head, std::function<std::pair<std::size_t, std::size_t>()> count)
      : head_(std::move(head)), count_(std::move(count)), terminal_(::isatty(STDERR_FILENO) == 1), t0_(Clock::now()),
        thread_([this] { loop(); }) {}
  ~StageProgress() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
    if (terminal_) std::fprintf(stderr, "\n");
  }

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    std::pair<std::size_t, std::size_t> last{~std::size_t{0}, 0};
    while (!stop_) {
      const auto [done, total] = count_();
      if (terminal_ || std::pair{done, total} != last) print(done, total);
      last = {done, total};
      wake_.wait_for(lock, std::chrono::seconds(terminal_ ? 1 : 5), [this] { return stop_; });
    }
  }
  void print(std::size_t done, std::size_t total) const {
    const double elapsed = seconds_since(t0_);
    std::string eta = "ETA unknown";
    if (done > 0 && total >= done)
      eta = fmt::format("ETA {}", duration_text(elapsed / static_cast<double>(done) * static_cast<double>(total - done)));
    const std::string line = fmt::format("{}: {}/{} done, {} elapsed, {}", head_, done, total, duration_text(elapsed), eta);
    if (terminal_)
      std::fprintf(stderr, "\r\033[K%s", line.c_str());
    else
      std::fprintf(stderr, "%s\n", line.c_str());
  }

  std::string head_;
  std::function<std::pair<std::size_t, std::size_t>()> count_;
  bool terminal_;
  Clock::time_point t0_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

// A theory job's stdout -> its result file (valid JSON only), atomically.
bool keep_result(const StageJob& job) {
  std::ifstream in(job.log);
  try {
    const json j = json::parse(in);
    io::write_text_atomically(job.done, j.dump(2) + "\n");
  } catch (const std::exception&) {
    return false;
  }
  std::error_code ec;
  fs::remove(job.log, ec);
  return true;
}

struct StageReport {
  json marker;
  bool completed = false;
};

// The parallel granpack stages run on the executor, and the sweeps take it
// for their runs; the Python stages and the single all-core jobs run here.
StageReport run_stage(const Stage& stage, const fs::path& dir, const std::string& head, const std::string& python,
                      const Executor& executor) {
  const auto t0 = Clock::now();
  if (stage.before) stage.before(dir);
  std::vector<StageJob> all = stage.jobs(dir), todo;
  for (const StageJob& j : all)
    if (j.done.empty() || !fs::exists(j.done)) todo.push_back(j);
  const std::size_t skipped = all.size() - todo.size();
  std::vector<Job> jobs;
  for (const StageJob& j : todo) {
    fs::create_directories(j.log.parent_path());
    if (!j.done.empty()) fs::create_directories(j.done.parent_path());
    jobs.push_back({continuing_arguments(j), j.log});
    if (executor.kind != Executor::Kind::Local && !stage.python && j.arguments.at(0) == "sweep")
      jobs.back().arguments.insert(jobs.back().arguments.end(), {"--executor", executor.url});
  }
  fmt::print(stderr, "{}: {}: {} jobs{}\n", head, stage.title, jobs.size(),
             skipped > 0 ? fmt::format(" ({} finished earlier, skipped)", skipped) : "");
  std::atomic<std::size_t> finished{0};
  json failed = json::array();
  bool interrupted_or_rejected = false;
  {
    const StageProgress progress(head + " " + stage.id, [&]() -> std::pair<std::size_t, std::size_t> {
      if (stage.sub_progress) return stage.sub_progress(dir);
      return {finished.load(), jobs.size()};
    });
    const PoolSettings pool{stage.python ? fs::path(python) : current_executable(),
                            stage.parallel ? std::vector<std::string>{"OMP_NUM_THREADS=1"} : std::vector<std::string>{},
                            stage.parallel ? available_cores() : 1};
    const bool distributed = stage.parallel && !stage.python;
    run_jobs_on(distributed ? executor : Executor{}, jobs, pool, [&](const JobOutcome& o) {
      const StageJob& j = todo[o.index];
      ++finished;
      bool ok = o.exit_code == 0;
      if (ok && j.stdout_is_result) ok = keep_result(j);
      if (!ok) {
        failed.push_back({{"arguments", j.arguments}, {"exit_code", o.exit_code}, {"log", fs::relative(j.log, dir).string()}});
        // Exit 1 (no equilibrium, no convergence) is a result and is not retried;
        // a rejected input or a killed job leaves the stage unfinished.
        if (o.exit_code != 1) interrupted_or_rejected = true;
      }
      return true;
    });
  }
  StageReport r;
  r.completed = !interrupted_or_rejected;
  r.marker = {{"stage", stage.id},       {"title", stage.title},  {"completed", r.completed}, {"jobs", all.size()},
              {"skipped_jobs", skipped}, {"failed_jobs", failed}, {"wall_s", seconds_since(t0)}};
  fmt::print(stderr, "{}: {} {} in {}{}\n", head, stage.id, r.completed ? "finished" : "NOT finished",
             duration_text(seconds_since(t0)), failed.empty() ? "" : fmt::format(" ({} jobs failed, see DIR/stages/{}.json)",
                                                                                 failed.size(), stage.id));
  return r;
}

bool has_command(CLI::App& app, const std::string& name) {
  for (const CLI::App* c : app.get_subcommands([](CLI::App*) { return true; }))
    if (c->get_name() == name) return true;
  return false;
}

// The run's directory: --out DIR or --resume DIR (one of them).
std::string reproduce_dir(const ReproduceOptions& o) {
  if (!o.resume.empty() && !o.out.empty() && fs::absolute(o.resume) != fs::absolute(o.out))
    throw InputError(fmt::format("--resume {} and --out {}: give one directory (--resume DIR is --out DIR)", o.resume, o.out));
  const std::string out_dir = o.resume.empty() ? o.out : o.resume;
  if (out_dir.empty()) throw InputError("--out DIR (or --resume DIR) is required");
  if (!o.resume.empty() && !fs::exists(fs::path(o.resume) / "plan.json"))
    throw InputError(fmt::format("--resume {}: no plan.json there (not a granpack reproduce directory)", o.resume));
  if (fs::exists(out_dir) && !fs::is_directory(out_dir))
    throw InputError(fmt::format("--out {}: exists and is not a directory", out_dir));
  return out_dir;
}

// The scale asked for, or the one DIR was made with (`earlier`: its
// plan.json, null for a new DIR); another scale in the same DIR is refused.
ReproduceScale scale_for(const std::string& asked, const json& earlier, const std::string& out_dir) {
  const std::string name = !asked.empty() ? asked : earlier.is_object() ? earlier["scale"].value("name", "quick") : "quick";
  const ReproduceScale scale = reproduce_scale(name);
  if (!earlier.is_null() && earlier.value("scale", json()) != json(scale))
    throw InputError(fmt::format("--out {}: holds a reproduction at --scale {} with other settings; resume it with that "
                                 "--scale, or use another directory",
                                 out_dir, earlier.value("scale", json::object()).value("name", "?")));
  return scale;
}

void run_reproduce(const ReproduceOptions& o, bool has_analyze) {
  const std::string out_dir = reproduce_dir(o);
  const Executor executor = parse_executor(o.executor);
  if (executor.kind == Executor::Kind::Pipe)
    throw InputError(fmt::format("--executor {}: granpack.sweep's own form, not for reproduce", o.executor));
  const fs::path dir = fs::absolute(out_dir);
  const json earlier = io::read_json_or_null(dir / "plan.json");
  const ReproduceScale scale = scale_for(o.scale, earlier, out_dir);
  const json plan_scale = scale;
  const std::string python = GRANPACK_PYTHON;
  const fs::path script = python_script("figures.py");
  const std::vector<Stage> stages = reproduce_stages(scale, has_analyze, python, script);

  RunOutput out(dir, "reproduce", earlier.is_null() ? LogStart::Fresh : LogStart::Continued);
  json ids = json::array();
  for (const Stage& s : stages) ids.push_back(s.id);
  io::write_text_atomically(out.file("plan.json"),
                            json{{"scale", plan_scale}, {"stages", ids}, {"program_version", GRANPACK_VERSION}}.dump(2) + "\n");
  fs::create_directories(dir / "stages");
  out.log({{"event", "start"}, {"scale", scale.name}, {"resumed", !earlier.is_null()}});
  const auto t0 = Clock::now();
  json statuses = json::array();
  std::vector<std::string> problems;
  std::string unfinished_before;  // the first stage that did not finish, if any
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const Stage& stage = stages[i];
    const std::string head = fmt::format("reproduce [{}/{}]", i + 1, stages.size());
    const fs::path marker = dir / "stages" / (stage.id + ".json");
    json m = io::read_json_or_null(marker);
    std::string status;
    if (stage.id != "figures" && m.is_object() && m.value("completed", false)) {
      fmt::print(stderr, "{}: {}: finished earlier, skipped\n", head, stage.id);
      status = "skipped (finished earlier)";
    } else if (const std::string why = stage.unavailable ? stage.unavailable() : std::string(); !why.empty()) {
      fmt::print(stderr, "{}: {}: not available: {}\n", head, stage.id, why);
      m = {{"stage", stage.id}, {"title", stage.title}, {"completed", false}, {"unavailable", why}};
      io::write_text_atomically(marker, m.dump(2) + "\n");
      status = "unavailable";
      if (stage.id == "figures") problems.push_back(fmt::format("no report: {}", why));
    } else {
      const StageReport r = run_stage(stage, dir, head, python, executor);
      m = r.marker;
      if (!unfinished_before.empty() && r.completed) {
        m["completed"] = false;
        m["after_unfinished_stage"] = unfinished_before;
      }
      if (!r.completed && unfinished_before.empty()) unfinished_before = stage.id;
      io::write_text_atomically(marker, m.dump(2) + "\n");
      status = r.completed ? "ran" : "not finished";
      if (!r.completed || !m["failed_jobs"].empty())
        problems.push_back(fmt::format("stage {}: {} failed jobs (DIR/stages/{}.json)", stage.id, m["failed_jobs"].size(), stage.id));
    }
    out.log({{"event", "stage"}, {"stage", stage.id}, {"status", status}});
    statuses.push_back({{"stage", stage.id}, {"status", status}, {"record", m}});
  }
  const double wall = seconds_since(t0);
  out.write_summary({{"scale", plan_scale},
                     {"stages", statuses},
                     {"wall_s", wall},
                     {"completed", problems.empty()},
                     {"problems", problems},
                     {"report", fs::exists(dir / "report.html") ? json("report.html") : json()}});
  out.log({{"event", "end"}, {"wall_s", wall}});
  fmt::print("reproduce: --scale {} in {} -> {}\n", scale.name, duration_text(wall),
             fs::exists(dir / "report.html") ? (dir / "report.html").string() : dir.string());
  if (!problems.empty()) {
    std::string text;
    for (const auto& p : problems) text += "\n  " + p;
    throw PhysicsError(fmt::format("reproduce finished with problems (rerun with --resume {} to retry):{}", out_dir, text));
  }
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  auto* cmd = app.add_subcommand("reproduce", "The paper's figures and numbers end to end: sweeps, moduli, theories, analysis, "
                                              "then DIR/report.html and report.md (docs/reproduce.md)");
  cmd->add_option("--scale", o->scale,
                  "quick (N = 1000, minutes; make demo) or paper (N = 10000, 8 pressures, 3 seeds: hours); tiny is for "
                  "tests (default: the scale DIR was made with, else quick)")
      ->check(CLI::IsMember({"quick", "paper", "tiny"}));
  cmd->add_option("--out", o->out, "output directory; a rerun into it skips the finished stages");
  cmd->add_option("--resume", o->resume, "continue an interrupted reproduction in DIR (the same as --out DIR)");
  cmd->add_option("--executor", o->executor,
                  "where the parallel jobs and the sweeps' runs go: local (the default) or dask://HOST:PORT (docs/python.md "
                  "\"Sweeps on Dask or MPI\"); the figures are drawn here. Not stored: a rerun takes it again");
  CLI::App* root = &app;
  cmd->callback([o, root] { run_reproduce(*o, has_command(*root, "analyze")); });
}

}  // namespace granpack::cli

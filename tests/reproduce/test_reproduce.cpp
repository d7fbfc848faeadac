// granpack reproduce (interface) at --scale tiny (N of a few
// hundred, two pressures, one seed): the run goes end to end and writes
// every figure its stages can make and a table row for every number of
// python/paper_table.py; the report is redrawn from the run's JSON (edit a
// result, rerun python/figures.py, the report changes); the run is killed
// after its first stage and resumed, which must not redo that stage; a
// second run with the same seeds gives the same packings.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "workflow/reproduce_plan.h"
#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_json(const fs::path& path) { return json::parse(read_text(path)); }

// The keys of the paper's table (python/paper_table.py PAPER), in order.
std::vector<std::string> paper_keys(const fs::path& scratch) {
  const fs::path out = scratch / "keys.txt";
  const std::string cmd = std::string("'") + GRANPACK_PYTHON + "' -c \"import sys; sys.path.insert(0, '" + GRANPACK_SOURCE_DIR +
                          "/python'); import paper_table; print('\\n'.join(paper_table.PAPER))\" > '" + out.string() + "'";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
  std::vector<std::string> keys;
  std::stringstream in(read_text(out));
  for (std::string k; std::getline(in, k);)
    if (!k.empty()) keys.push_back(k);
  return keys;
}

// key -> the row of figures/paper_vs_granpack.csv (its text after the key).
std::map<std::string, std::string> table(const fs::path& dir) {
  std::map<std::string, std::string> rows;
  std::stringstream in(read_text(dir / "figures" / "paper_vs_granpack.csv"));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) rows[line.substr(0, line.find(','))] = line;
  return rows;
}

// Whether the process runs (not ended, not a zombie that nobody reaps: its
// parent, the shell that started it, has exited).
bool running(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  const std::string stat = read_text(fmt::format("/proc/{}/stat", pid));
  const auto close = stat.rfind(')');
  return close != std::string::npos && close + 2 < stat.size() && stat[close + 2] != 'Z';
}

// Starts `reproduce --scale tiny --out dir` and kills it (SIGTERM, which it
// passes on to its children) once its first stage (sweep3d) has finished.
void run_until_first_stage(const fs::path& dir, const fs::path& scratch) {
  const fs::path pid_file = scratch / "pid", log = scratch / (dir.filename().string() + "_killed.log");
  const std::string start = std::string("'") + std::getenv("GRANPACK_BIN") + "' reproduce --scale tiny --out '" + dir.string() +
                            "' > '" + log.string() + "' 2>&1 & echo $! > '" + pid_file.string() + "'";
  ASSERT_EQ(std::system(start.c_str()), 0);
  const pid_t pid = std::stoi(read_text(pid_file));
  const fs::path first = dir / "stages" / "sweep3d.json";
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(first) && running(pid) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(300))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(first)) << read_text(log);
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  while (running(pid)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

// One tiny reproduction, killed after its first stage and resumed: the
// tests below read its files.
class ReproduceTiny : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = testing::scratch_dir("reproduce_tiny");
    dir_ = scratch_ / "run";
    run_until_first_stage(dir_, scratch_);
    killed_with_report_ = fs::exists(dir_ / "report.md");
    marker_ = read_text(dir_ / "stages" / "sweep3d.json");
    sweep_time_ = fs::last_write_time(dir_ / "sweep3d" / "sweep.json");
    result_ = testing::run_granpack("reproduce --resume '" + dir_.string() + "'", scratch_);
  }
  static fs::path scratch_, dir_;
  static testing::CommandResult result_;
  static bool killed_with_report_;
  static std::string marker_;
  static fs::file_time_type sweep_time_;
};
fs::path ReproduceTiny::scratch_, ReproduceTiny::dir_;
testing::CommandResult ReproduceTiny::result_;
bool ReproduceTiny::killed_with_report_ = true;
std::string ReproduceTiny::marker_;
fs::file_time_type ReproduceTiny::sweep_time_;

TEST_F(ReproduceTiny, ResumesWithoutRedoingTheFinishedStage) {
  ASSERT_EQ(result_.exit_code, 0) << result_.output;
  EXPECT_FALSE(killed_with_report_) << "killed too late to test the resume";
  EXPECT_NE(result_.output.find("sweep3d: finished earlier, skipped"), std::string::npos) << result_.output;
  EXPECT_EQ(fs::last_write_time(dir_ / "sweep3d" / "sweep.json"), sweep_time_) << "the finished sweep was redone";
  EXPECT_EQ(read_text(dir_ / "stages" / "sweep3d.json"), marker_);
  for (const auto& stage : read_json(dir_ / "summary.json").at("stages"))
    if (stage.at("stage") != "sweep3d") {
      EXPECT_NE(stage.at("status"), "skipped (finished earlier)") << stage.dump();
    }
}

TEST_F(ReproduceTiny, WritesEveryFigureAndATableRowPerPaperNumber) {
  ASSERT_EQ(result_.exit_code, 0) << result_.output;
  for (const char* f : {"report.html", "report.md", "summary.json", "plan.json"}) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  // The figures of the stages this scale runs, each with the CSV behind it.
  std::vector<std::string> figures{"coord_a", "coord_c",  "exp_a",   "exp_b",   "mu13_a",   "mu13_b",    "kovermu",
                                   "alpha",   "nonaffine", "gamma",  "theory",  "fig2d_K",  "fig2d_mu",  "velocities",
                                   "distributions"};
  const json analyze = read_json(dir_ / "stages" / "analyze.json");
  if (analyze.value("completed", false)) figures.insert(figures.end(), {"zeta", "chains_a", "chains_b", "chains_c"});
  const std::string md = read_text(dir_ / "report.md");
  const std::string html = read_text(dir_ / "report.html");
  for (const auto& f : figures) {
    EXPECT_TRUE(fs::exists(dir_ / "figures" / (f + ".png"))) << f;
    if (f.rfind("chains", 0) != 0) {
      EXPECT_TRUE(fs::exists(dir_ / "figures" / (f + ".csv"))) << f;
    }
    // One self-contained page: the PNG inside it, not a link to the file.
    EXPECT_NE(html.find("' alt='" + f + "'>"), std::string::npos) << f << " not in report.html";
  }
  EXPECT_EQ(html.find("src='figures/"), std::string::npos) << "report.html links to a file instead of embedding it";
  EXPECT_NE(html.find("<img src='data:image/png;base64,"), std::string::npos);
  // A table of contents, a stage table that is true once the report is
  // written, and no disagreement left without a word on why.
  EXPECT_NE(md.find("## Contents\n\n- [Stages](#stages)"), std::string::npos);
  EXPECT_NE(html.find("<a href='#paper-vs-granpack'>"), std::string::npos);
  EXPECT_NE(md.find("| figures | completed (wrote this report) |"), std::string::npos);
  EXPECT_EQ(md.find("running now"), std::string::npos);
  const std::string disagreements = md.substr(md.find("### Disagreements"), md.find("How to read these") - md.find("### Disagreements"));
  std::istringstream lines(disagreements);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("- **", 0) == 0) {
      EXPECT_NE(line.find("->"), std::string::npos) << line;
      EXPECT_GT(line.size() - line.find(". ", line.find("->")), 4u) << "no reason given: " << line;
    }
  if (!analyze.value("completed", false)) {  // the report says why Figs. 10 and 11 are missing
    EXPECT_NE(md.find("zeta: the analyze stage is not available"), std::string::npos);
  }
  // Fig. 4a carries the gap EMT with a_1 R fitted to the run's own K(p)
  // (two pressures at this scale).
  EXPECT_TRUE(fs::exists(dir_ / "theory" / "gap_3d" / "p00.json"));
  EXPECT_NE(md.find("Gap EMT (Eqs. (35)-(37)"), std::string::npos);
  // Fig. 11a's packing: frictional, under uniaxial compression, judged on
  // sigma_zz at the preparation's tolerance.
  const json uniaxial = read_json(dir_ / "uniaxial" / "summary.json");
  EXPECT_TRUE(uniaxial.at("converged").get<bool>()) << uniaxial.at("diagnosis");
  EXPECT_TRUE(uniaxial.at("friction").get<bool>());
  EXPECT_EQ(uniaxial.at("stress_controlled"), "sigma_zz");
  EXPECT_LE(uniaxial.at("pressure_deviation").get<double>(), uniaxial.at("pressure_tolerance").get<double>());
  // The sound stage: pulses of both polarisations through the long packing,
  // inside the linear window, and drawn in the velocities figure.
  const json sound = read_json(dir_ / "sound" / "p1e06" / "summary.json");
  ASSERT_EQ(sound.at("pulses").size(), 2u);
  for (const auto& pulse : sound.at("pulses")) EXPECT_TRUE(pulse.at("linear").get<bool>()) << pulse.dump();
  EXPECT_NE(read_text(dir_ / "figures" / "velocities.csv").find("pulse"), std::string::npos);
  // Coord b is not planned at this scale: absent, with the reason.
  EXPECT_FALSE(fs::exists(dir_ / "figures" / "coord_b.png"));
  EXPECT_NE(md.find("- coord_b: sweep_friction was not run"), std::string::npos);

  // A row for every number the paper reports, in the CSV and in the report.
  const auto rows = table(dir_);
  for (const auto& key : paper_keys(scratch_)) EXPECT_TRUE(rows.count(key)) << key;
  EXPECT_NE(md.find("| Z (without rattlers) at 100 kPa | 6.14 |"), std::string::npos);
  EXPECT_NE(md.find("Poisson ratio of the simulations, the paper's printed formula"), std::string::npos);

  // The Z at 100 kPa in the table is the packing's own (sweep.json), and it
  // is a jammed frictionless packing: Z near isostatic 6 (tests/test_prepare
  // bounds N = 500: [6.0, 6.6]; N = 250 scatters more, hence 5.9).
  double Z = 0.0;
  const json sweep = read_json(dir_ / "sweep3d" / "sweep.json");
  for (const auto& r : sweep.at("runs"))
    if (r.at("p_target") == 1e5) Z = r.at("Z_nonrattler");
  EXPECT_GT(Z, 5.9);
  EXPECT_LT(Z, 6.6);
  EXPECT_NE(rows.at("Z_100kPa").find(fmt::format(",{},", Z)), std::string::npos) << rows.at("Z_100kPa") << " vs " << Z;
}

TEST_F(ReproduceTiny, ReportIsRedrawnFromTheRunsJson) {
  ASSERT_EQ(result_.exit_code, 0) << result_.output;
  const fs::path copy = scratch_ / "edited";
  fs::remove_all(copy);
  fs::copy(dir_, copy, fs::copy_options::recursive);
  // Change one result: the Z of the 100 kPa packing in the sweep's JSON.
  json sweep = read_json(copy / "sweep3d" / "sweep.json");
  for (auto& r : sweep["runs"])
    if (r["p_target"] == 1e5) r["Z_nonrattler"] = 7.25;
  std::ofstream(copy / "sweep3d" / "sweep.json") << sweep.dump(2);
  // A rerun into the directory skips the finished stages and redraws: the
  // seed tables (workflow/seed_tables.h), then figures.py.
  const auto redrawn = testing::run_granpack("reproduce --resume '" + copy.string() + "'", scratch_);
  ASSERT_EQ(redrawn.exit_code, 0) << redrawn.output;
  const std::string md = read_text(copy / "report.md");
  EXPECT_NE(md.find("| Z (without rattlers) at 100 kPa | 6.14 | Sec. IV E | 7.25 |"), std::string::npos);
  EXPECT_NE(table(copy).at("Z_100kPa"), table(dir_).at("Z_100kPa"));
  EXPECT_EQ(read_text(dir_ / "report.md").find("| 7.25 |"), std::string::npos);
}

TEST_F(ReproduceTiny, SameSeedsGiveTheSameNumbers) {
  ASSERT_EQ(result_.exit_code, 0) << result_.output;
  // The random part of the pipeline is the packings (everything after them
  // is a deterministic function of packing.h5): a second run with the same
  // seeds must give the same packings, bit for bit in every number.
  const fs::path again = scratch_ / "again";
  run_until_first_stage(again, scratch_);
  const json a = read_json(dir_ / "sweep3d" / "sweep.json"), b = read_json(again / "sweep3d" / "sweep.json");
  ASSERT_EQ(a.at("runs").size(), b.at("runs").size());
  for (std::size_t k = 0; k < a.at("runs").size(); ++k)
    for (const char* field : {"name", "converged", "p", "phi", "Z", "Z_nonrattler", "rattler_fraction", "unbalanced_force_ratio",
                              "steps"})
      EXPECT_EQ(a["runs"][k][field], b["runs"][k][field]) << field;
}

// A stage stopped inside a job: the job continues with its command's own
// --resume, so a sweep keeps the runs it finished (a rerun with --out would
// start them all again, and remove their summaries first).
TEST(Reproduce, AnInterruptedJobContinuesWithItsResume) {
  const fs::path scratch = testing::scratch_dir("reproduce_continue");
  const fs::path sweep = scratch / "sweep3d", prepare = scratch / "uniaxial";
  const StageJob sweep_job{{"sweep", "--pressures", "1e5", "--out", sweep.string()}, scratch / "sweep.log", sweep / "summary.json"};
  const StageJob prepare_job{{"prepare", "--N", "150", "--out", prepare.string()}, scratch / "prepare.log", prepare / "summary.json"};
  const StageJob theory_job{{"theory", "emt"}, scratch / "emt.out", prepare / "emt.json", true};
  EXPECT_EQ(continuing_arguments(sweep_job), sweep_job.arguments);
  EXPECT_EQ(continuing_arguments(prepare_job), prepare_job.arguments);
  fs::create_directories(sweep);
  std::ofstream(sweep / "sweep_options.json") << "{}";
  fs::create_directories(prepare / "checkpoint");
  std::ofstream(prepare / "checkpoint" / "state.h5") << "";
  EXPECT_EQ(continuing_arguments(sweep_job), (std::vector<std::string>{"sweep", "--resume", sweep.string()}));
  EXPECT_EQ(continuing_arguments(prepare_job), (std::vector<std::string>{"prepare", "--resume", prepare.string()}));
  EXPECT_EQ(continuing_arguments(theory_job), theory_job.arguments);
}

TEST(Reproduce, BadInputExits2AndNamesTheKey) {
  const fs::path scratch = testing::scratch_dir("reproduce_bad");
  auto r = testing::run_granpack("reproduce --scale huge --out '" + (scratch / "x").string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--scale"), std::string::npos) << r.output;
  r = testing::run_granpack("reproduce --resume '" + (scratch / "nothing").string() + "'", scratch);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no plan.json"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(scratch / "x"));
  EXPECT_FALSE(fs::exists(scratch / "nothing"));
}

}  // namespace
}  // namespace granpack

// Checkpoints written by granpack 0.1.0 (tests/data/checkpoints_0.1.0,
// README there) resume with today's code: each is continued with --resume
// and must end where today's uninterrupted run of the same command ends
// (prepare: packing.h5, trajectory.csv, summary.json, to the bit; moduli:
// summary.json but its wall times, traces.csv, log.jsonl, to the rounding
// of the old time step, below). The cases cover
// every part of the progress documents: a preparation inside FIRE's
// enthalpy stages, inside a trial increment of the damped compression
// (with its "accepted" extra state), inside the final relaxation at fixed
// cell, a frictional FIRE run; strain-step moduli in the settling, inside
// a step's relaxation (with the "reference" extra state), and in the
// second alpha (with the first alpha's results in the tally).
#include "robustness_support.h"

namespace granpack {
namespace {

using nlohmann::json;
using testing::file_text;

const std::filesystem::path kOld = std::filesystem::path(GRANPACK_TEST_DATA) / "checkpoints_0.1.0";

std::filesystem::path copy_of(const std::string& name, const std::filesystem::path& scratch) {
  const auto dir = scratch / name;
  std::filesystem::remove_all(dir);
  std::filesystem::copy(kOld / name, dir, std::filesystem::copy_options::recursive);
  return dir;
}

struct PrepareCase {
  const char* name;
  const char* arguments;  // the command the checkpoint was taken from (tests/data/checkpoints_0.1.0/README.md)
  int exit_code;          // of the finished run (1: its step budget ends it)
};

const PrepareCase kPrepareCases[] = {
    {"prepare_fire", "prepare --N 200 --p 1e5 --relaxer fire --seed 3 --checkpoint-every 700", 0},
    {"prepare_damped_trial", "prepare --N 200 --p 1e5 --relaxer damped --seed 4 --checkpoint-every 900 --max-steps 70000", 1},
    {"prepare_relax_final", "prepare --N 200 --p 1e5 --protocol relax --seed 2 --checkpoint-every 500", 0},
    {"prepare_frictional", "prepare --N 200 --p 1e5 --friction on --seed 2 --checkpoint-every 500", 0},
};

class ResumeOldPrepare : public ::testing::TestWithParam<PrepareCase> {};

TEST_P(ResumeOldPrepare, EndsInTheBitsOfTodaysUninterruptedRun) {
  const PrepareCase c = GetParam();
  const auto scratch = testing::scratch_dir(std::string("resume_old_") + c.name);
  const auto reference = scratch / "reference";
  const auto ref = testing::run_granpack(std::string(c.arguments) + " --out '" + reference.string() + "'", scratch);
  ASSERT_EQ(ref.exit_code, c.exit_code) << ref.output;
  const auto dir = copy_of(c.name, scratch);
  const auto resumed = testing::run_granpack("prepare --resume '" + dir.string() + "'", scratch);
  ASSERT_EQ(resumed.exit_code, c.exit_code) << resumed.output;
  testing::expect_same_state(reference / "packing.h5", dir / "packing.h5");
  EXPECT_EQ(file_text(reference / "trajectory.csv"), file_text(dir / "trajectory.csv"));
  testing::expect_same_summary(reference / "summary.json", dir / "summary.json");
}

INSTANTIATE_TEST_SUITE_P(Stages, ResumeOldPrepare, ::testing::ValuesIn(kPrepareCases),
                         [](const ::testing::TestParamInfo<PrepareCase>& i) { return std::string(i.param.name); });

class ResumeOldModuli : public ::testing::TestWithParam<const char*> {};

TEST_P(ResumeOldModuli, EndsInTheResultsOfTodaysUninterruptedRun) {
  const std::string name = GetParam();
  const auto scratch = testing::scratch_dir("resume_old_" + name);
  const auto input = scratch / "packing.h5";
  std::filesystem::copy_file(kOld / "moduli_input.h5", input, std::filesystem::copy_options::overwrite_existing);
  const auto reference = scratch / "reference";
  const auto ref = testing::run_granpack("moduli --in '" + input.string() +
                                             "' --method dynamic --alpha 1,0.5 --relative-tolerance 1e-2 --checkpoint-every 300 "
                                             "--out '" + reference.string() + "'",
                                         scratch);
  ASSERT_EQ(ref.exit_code, 0) << ref.output;
  // The checkpoint names its input by the absolute path it had where it was
  // written: point it at the same packing here.
  const auto dir = copy_of(name, scratch);
  for (const auto& entry : std::filesystem::directory_iterator(dir / "checkpoint"))
    if (entry.path().extension() == ".json") {
      json progress = json::parse(file_text(entry.path()));
      progress.at("options")["in"] = input.string();
      std::ofstream(entry.path()) << progress.dump() << "\n";
    }
  const auto resumed = testing::run_granpack("moduli --resume '" + dir.string() + "'", scratch);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  // Not to the bit: the checkpoint holds the relaxation's time step as
  // 0.1.0 computed it from omega_max, and today's stiffness matrix (one
  // general contact block for frictional and frictionless springs) rounds
  // that omega one ulp apart. A resumed run keeps the old step. Measured,
  // the moduli then differ by at most 7e-13 relative and the residuals of
  // a relaxation (its final force ratio, the +d/-d difference) by 7e-10:
  // tolerances 1e-10 and 1e-8 leave margins above 10, while a field read
  // wrong would change the results at the strain's own scale (1e-6).
  const testing::Closeness closeness{
      .tolerance = 1e-10,
      .residual_tolerance = 1e-8,
      .residual_keys = {"force_ratio", "torque_ratio", "unbalanced_final", "torque_final", "plus_minus_difference"},
      // fields added since 0.1.0, absent from the results it wrote
      .added_keys = {"friction_coefficient", "mobilised_before", "mobilised_after", "mobilised_plus", "mobilised_minus"}};
  testing::expect_close_json(testing::without_wall_times(json::parse(file_text(dir / "summary.json"))),
                             testing::without_wall_times(json::parse(file_text(reference / "summary.json"))), closeness);
  EXPECT_EQ(file_text(reference / "traces.csv"), file_text(dir / "traces.csv"));  // 10 digits
  std::istringstream resumed_log(file_text(dir / "log.jsonl")), reference_log(file_text(reference / "log.jsonl"));
  std::string resumed_line, reference_line;
  std::size_t lines = 0;
  while (std::getline(reference_log, reference_line)) {
    ASSERT_TRUE(std::getline(resumed_log, resumed_line)) << "the resumed log ends after " << lines << " lines";
    testing::expect_close_json(json::parse(resumed_line), json::parse(reference_line), closeness,
                               "log line " + std::to_string(++lines));
  }
  EXPECT_FALSE(std::getline(resumed_log, resumed_line)) << "the resumed log is longer";
}

INSTANTIATE_TEST_SUITE_P(Phases, ResumeOldModuli, ::testing::Values("moduli_settle", "moduli_step", "moduli_second_alpha"),
                         [](const ::testing::TestParamInfo<const char*>& i) { return std::string(i.param); });

}  // namespace
}  // namespace granpack

#include "workflow/reproduce_plan.h"

#include "workflow/seed_tables.h"
#include "workflow/sweep_plan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "core/error.h"

namespace granpack {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string join(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += fmt::format("{}{:g}", out.empty() ? "" : ",", x);
  return out;
}

std::string number(double x) { return fmt::format("{:.17g}", x); }

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw PhysicsError(fmt::format("{}: missing (the stage that writes it did not finish)", file.string()));
  try {
    return json::parse(in);
  } catch (const std::exception& e) {
    throw PhysicsError(fmt::format("{}: not valid JSON ({})", file.string(), e.what()));
  }
}

// The sweeps the later stages read, by stage id (also their folder in DIR).
const char* const kSweeps[] = {"sweep3d", "sweep2d", "finite_size"};

struct Packing {
  std::string sweep, name;
  int dim = 3;
  double p_target = 0.0;
  long long seed = 0;
  fs::path file;  // packing.h5
};

// The converged runs of a finished sweep (none when the sweep is absent).
std::vector<Packing> converged_packings(const fs::path& dir, const std::string& sweep) {
  std::vector<Packing> out;
  const fs::path file = dir / sweep / "sweep.json";
  if (!fs::exists(file)) return out;
  const json sweep_json = read_json(file);  // named: a range-for over a temporary's member dangles
  for (const json& r : sweep_json.at("runs")) {
    if (!r.at("converged").get<bool>()) continue;
    Packing p{sweep, r.at("name").get<std::string>(), r.at("dim").get<int>(), r.at("p_target").get<double>(),
              r.at("seed").get<long long>(), {}};
    p.file = dir / sweep / "runs" / p.name / "packing.h5";
    out.push_back(p);
  }
  return out;
}

bool same_pressure(double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(b); }

StageJob granpack_job(std::vector<std::string> args, const fs::path& out_dir, const fs::path& log) {
  return {std::move(args), log, out_dir / "summary.json", false};
}

}  // namespace

std::vector<std::string> continuing_arguments(const StageJob& job) {
  if (job.stdout_is_result || job.done.empty() || job.arguments.empty()) return job.arguments;
  const fs::path dir = job.done.parent_path();  // granpack_job: DIR/summary.json
  const std::string& command = job.arguments.front();
  if (command == "sweep" && fs::exists(dir / "sweep_options.json")) return {"sweep", "--resume", dir.string()};
  if ((command == "prepare" || command == "moduli") && fs::exists(dir / "checkpoint" / "state.h5"))
    return {command, "--resume", dir.string()};
  return job.arguments;
}

namespace {

// `granpack theory ...` printing its JSON into `result`.
StageJob theory_job(std::vector<std::string> args, const fs::path& result) {
  args.insert(args.begin(), "theory");
  return {std::move(args), fs::path(result.string() + ".out"), result, true};
}

std::vector<StageJob> sweep_jobs(const fs::path& dir, const std::string& id, std::size_t N, const std::vector<double>& pressures,
                                 long long seeds, int dim, bool friction) {
  const fs::path out = dir / id;
  return {granpack_job({"sweep", "--pressures", join(pressures), "--seeds", std::to_string(seeds), "--N", std::to_string(N),
                        "--dims", std::to_string(dim), "--friction", friction ? "on" : "off", "--relaxer", "fire",
                        "--out", out.string()},
                       out, dir / "logs" / (id + ".log"))};
}

// The frictional packing under uniaxial compression, seed 1 (Fig. 11a).
std::vector<StageJob> uniaxial_jobs(const fs::path& dir, const ReproduceScale& s) {
  const fs::path out = dir / "uniaxial";
  return {granpack_job({"prepare", "--protocol", "uniaxial", "--friction", "on", "--N", std::to_string(s.N_uniaxial), "--p",
                        number(s.uniaxial_stress_Pa), "--seed", "1", "--out", out.string()},
                       out, dir / "logs" / "uniaxial.log")};
}

// The uniaxial packing, when its preparation converged.
std::optional<fs::path> converged_uniaxial_packing(const fs::path& dir) {
  const fs::path summary = dir / "uniaxial" / "summary.json";
  if (!fs::exists(summary) || !read_json(summary).at("converged").get<bool>()) return std::nullopt;
  return dir / "uniaxial" / "packing.h5";
}

std::string sound_name(double p) { return fmt::format("p{}", pressure_label(p)); }

// The long packings of the sound pulses, seed 1.
std::vector<StageJob> sound_packing_jobs(const fs::path& dir, const ReproduceScale& s) {
  std::vector<StageJob> jobs;
  for (double p : s.sound_pressures_Pa) {
    const fs::path out = dir / "sound_packings" / sound_name(p);
    jobs.push_back(granpack_job({"prepare", "--N", std::to_string(s.N_sound), "--p", number(p), "--aspect",
                                 fmt::format("{:g},1,1", s.sound_aspect), "--seed", "1", "--out", out.string()},
                                out, dir / "logs" / "sound_packings" / (sound_name(p) + ".log")));
  }
  return jobs;
}

// A pulse of each polarisation at alpha = 1 through each converged long packing.
std::vector<StageJob> sound_jobs(const fs::path& dir, const ReproduceScale& s) {
  std::vector<StageJob> jobs;
  for (double p : s.sound_pressures_Pa) {
    const fs::path packing = dir / "sound_packings" / sound_name(p);
    if (!fs::exists(packing / "summary.json") || !read_json(packing / "summary.json").at("converged").get<bool>()) continue;
    const fs::path out = dir / "sound" / sound_name(p);
    jobs.push_back(granpack_job({"sound", "--in", (packing / "packing.h5").string(), "--alpha", "1", "--wavelength",
                                 fmt::format("{:g}", s.sound_wavelength_diameters), "--out", out.string()},
                                out, dir / "logs" / "sound" / (sound_name(p) + ".log")));
  }
  return jobs;
}

// (runs with summary.json, runs) of a sweep that is running or ran.
std::pair<std::size_t, std::size_t> sweep_progress(const fs::path& sweep_dir) {
  std::size_t done = 0, total = 0;
  std::error_code ec;
  for (const auto& run : fs::directory_iterator(sweep_dir / "runs", ec)) {
    ++total;
    done += fs::exists(run.path() / "summary.json") ? 1 : 0;
  }
  return {done, total};
}

std::vector<StageJob> moduli_jobs(const fs::path& dir, const ReproduceScale& s) {
  std::vector<StageJob> jobs;
  for (const char* sweep : kSweeps)
    for (const Packing& p : converged_packings(dir, sweep)) {
      const bool reference = p.dim == 3 && same_pressure(p.p_target, s.reference_pressure_Pa);
      const fs::path out = dir / "moduli" / p.sweep / p.name;
      jobs.push_back(granpack_job({"moduli", "--in", p.file.string(), "--method", "linear", "--alpha",
                                   join(reference ? s.reference_alphas : s.alphas), "--out", out.string()},
                                  out, dir / "logs" / "moduli" / (p.sweep + "_" + p.name + ".log")));
    }
  // Beyond the paper: the frictional packings as they are, with their own
  // springs (the default for a packing held by friction; its law's alpha).
  for (const Packing& p : converged_packings(dir, "sweep_friction")) {
    const fs::path out = dir / "moduli" / p.sweep / p.name;
    jobs.push_back(granpack_job({"moduli", "--in", p.file.string(), "--method", "linear", "--out", out.string()}, out,
                                dir / "logs" / "moduli" / (p.sweep + "_" + p.name + ".log")));
  }
  return jobs;
}

// The paper's strain steps on the reference packing of seed 1 (Fig. 8, MD of Fig. 7).
std::vector<StageJob> dynamic_jobs(const fs::path& dir, const ReproduceScale& s) {
  for (const Packing& p : converged_packings(dir, "sweep3d"))
    if (p.seed == 1 && same_pressure(p.p_target, s.reference_pressure_Pa)) {
      const fs::path out = dir / "moduli_dynamic";
      return {granpack_job({"moduli", "--in", p.file.string(), "--method", "dynamic", "--alpha", join(s.dynamic_alphas),
                            "--strain", fmt::format("{:g}", s.dynamic_strain), "--relative-tolerance",
                            fmt::format("{:g}", s.dynamic_relative_tolerance), "--out", out.string()},
                           out, dir / "logs" / "moduli_dynamic.log")};
    }
  return {};
}

// The fitted Z(p), phi(p) of a sweep as `theory emt --corrected` options
// (empty when the sweep could not fit them).
std::vector<std::string> fit_options(const fs::path& dir, const std::string& sweep) {
  const fs::path file = dir / sweep / "sweep.json";
  if (!fs::exists(file)) return {};
  const json sweep_json = read_json(file);
  for (const json& f : sweep_json.at("fits")) {
    const json& z = f.at("Z_nonrattler");
    const json& phi = f.at("phi");
    if (f.at("friction") != "off" || !z.at("fitted").get<bool>() || !phi.at("fitted").get<bool>()) continue;
    return {"--Zc", number(z.at("Z_c")),   "--p0", number(z.at("p0")),   "--a", number(z.at("a")),
            "--phic", number(phi.at("phi_c")), "--p1", number(phi.at("p1")), "--b", number(phi.at("b"))};
  }
  return {};
}

// Log-spaced pressures over the sweep's range (a smooth theory curve).
std::vector<double> curve_pressures(const std::vector<double>& pressures, int points) {
  double lo = pressures.front(), hi = pressures.front();
  for (double p : pressures) lo = std::min(lo, p), hi = std::max(hi, p);
  std::vector<double> out;
  for (int k = 0; k < points; ++k)
    out.push_back(lo * std::pow(hi / lo, points > 1 ? static_cast<double>(k) / (points - 1) : 0.0));
  return out;
}

// The moduli stage's linear-response K at alpha = 1 of one packing (an MD
// point of Fig. 4a), with the p it was measured at and the packing's phi_nr
// (the theories' contact density is phi_nr Z_nr, docs/theory.md "Contact density").
struct MeasuredBulk {
  double p_target = 0.0, p = 0.0, phi_nonrattler = 0.0, K = 0.0;
};

std::optional<MeasuredBulk> measured_bulk(const fs::path& dir, const Packing& packing) {
  const fs::path file = dir / "moduli" / packing.sweep / packing.name / "summary.json";
  if (!fs::exists(file)) return std::nullopt;  // the moduli job failed (exit 1): no K
  const json m = read_json(file);
  if (!m.contains("linear")) return std::nullopt;
  const json at_one = m.at("linear").value("1", json());  // keyed by alpha
  if (!at_one.is_object() || !at_one.value("K", json()).is_number()) return std::nullopt;
  const double K = at_one.at("K").get<double>();
  if (!(K > 0.0) || !std::isfinite(K)) return std::nullopt;
  const json prepared = read_json(packing.file.parent_path() / "summary.json");
  return MeasuredBulk{packing.p_target, m.at("p").get<double>(), prepared.at("phi_nonrattler").get<double>(), K};
}

std::vector<MeasuredBulk> measured_bulk_moduli(const fs::path& dir, const std::string& sweep) {
  std::vector<MeasuredBulk> out;
  for (const Packing& p : converged_packings(dir, sweep))
    if (const auto b = measured_bulk(dir, p)) out.push_back(*b);
  return out;
}

// "p1:K1,p2:K2,...", the input of `theory gap --fit`.
std::string fit_pairs(const std::vector<MeasuredBulk>& measured) {
  std::string out;
  for (const MeasuredBulk& b : measured) out += fmt::format("{}{}:{}", out.empty() ? "" : ",", number(b.p), number(b.K));
  return out;
}

std::vector<double> distinct_targets(const std::vector<MeasuredBulk>& measured) {
  std::vector<double> out;
  for (const MeasuredBulk& b : measured)
    if (std::none_of(out.begin(), out.end(), [&](double t) { return same_pressure(t, b.p_target); })) out.push_back(b.p_target);
  return out;
}

double mean_phi_at(const std::vector<MeasuredBulk>& measured, double p_target) {
  double sum = 0.0;
  int count = 0;
  for (const MeasuredBulk& b : measured)
    if (same_pressure(b.p_target, p_target)) sum += b.phi_nonrattler, ++count;
  return sum / count;
}

// Gap EMT (Eqs. (35)-(37)): a_1 R fitted to the run's own K(p) of the 3D
// frictionless packings, evaluated along p. Z_c = 6 as in Eq. (35); phi (of
// the non-rattlers) is held fixed, as in the model, at the mean of the lowest-pressure packings
// (the nearest to the p -> 0 state the gaps are counted in). One parameter
// needs K at two pressures at least, else no jobs (the report says why).
// Each job repeats the fit (cheap) so that every point carries it.
std::vector<StageJob> gap_emt_jobs(const fs::path& dir, const ReproduceScale& s) {
  constexpr double kZeroPressureContacts = 6.0;
  const std::vector<MeasuredBulk> measured = measured_bulk_moduli(dir, "sweep3d");
  const std::vector<double> targets = distinct_targets(measured);
  if (targets.size() < 2) return {};
  const double phi = mean_phi_at(measured, *std::min_element(targets.begin(), targets.end()));
  const std::string fit = fit_pairs(measured);
  const std::vector<double> grid = curve_pressures(s.pressures_Pa, s.corrected_emt_curve_points);
  std::vector<StageJob> jobs;
  for (std::size_t k = 0; k < grid.size(); ++k)
    jobs.push_back(theory_job({"gap", "--fit", fit, "--p", number(grid[k]), "--phi", number(phi), "--Zc",
                               number(kZeroPressureContacts)},
                              dir / "theory" / "gap_3d" / fmt::format("p{:02d}.json", k)));
  return jobs;
}

std::vector<StageJob> theory_jobs(const fs::path& dir, const ReproduceScale& s) {
  std::vector<StageJob> jobs;
  const fs::path root = dir / "theory";
  for (const char* sweep : {"sweep3d", "sweep2d"})
    for (const Packing& p : converged_packings(dir, sweep)) {
      const fs::path out = root / p.sweep / p.name;
      const bool reference = p.dim == 3 && same_pressure(p.p_target, s.reference_pressure_Pa);
      for (double a : reference ? s.reference_alphas : s.alphas)
        jobs.push_back(theory_job({"emt", "--in", p.file.string(), "--alpha", number(a)},
                                  out / fmt::format("emt_alpha{:g}.json", a)));
      if (p.dim != 3) continue;
      if (reference) {
        for (const char* a : {"0", "1"})  // the paper's sc-EMA example is alpha = 0 (Eqs. (46), (48))
          jobs.push_back(theory_job({"scema", "--in", p.file.string(), "--alpha", a}, out / fmt::format("scema_alpha{}.json", a)));
        std::vector<std::string> args{"single-particle", "--in", p.file.string(), "--alpha"};
        for (double a : s.reference_alphas) args.push_back(number(a));
        jobs.push_back(theory_job(args, out / "single_particle.json"));
      }
    }
  // Corrected EMT (Eqs. (12), (14) with Z(p), phi(p)): with the run's own
  // fits where the sweep has them, and with the paper's fits.
  for (const auto& [sweep, dim, pressures] : {std::tuple{"sweep3d", 3, s.pressures_Pa}, std::tuple{"sweep2d", 2, s.pressures_2d_N_per_m}}) {
    if (pressures.empty()) continue;
    const std::vector<std::string> own = fit_options(dir, sweep);
    const std::vector<double> grid = curve_pressures(pressures, s.corrected_emt_curve_points);
    for (const auto& [source, fit] : {std::pair{"own_fit", own}, std::pair{"paper_fit", std::vector<std::string>{}}}) {
      if (std::string(source) == "own_fit" && fit.empty()) continue;
      for (double a : {0.0, 1.0})
        for (std::size_t k = 0; k < grid.size(); ++k) {
          std::vector<std::string> args{"emt", "--corrected", "--dim", std::to_string(dim), "--p", number(grid[k]),
                                        "--alpha", number(a)};
          args.insert(args.end(), fit.begin(), fit.end());
          jobs.push_back(theory_job(args, root / fmt::format("corrected_{}d", dim) / source /
                                              fmt::format("alpha{:g}_p{:02d}.json", a, k)));
        }
    }
  }
  for (StageJob& j : gap_emt_jobs(dir, s)) jobs.push_back(std::move(j));
  return jobs;
}

std::vector<StageJob> analyze_jobs(const fs::path& dir, const ReproduceScale& s) {
  std::vector<StageJob> jobs;
  for (const Packing& p : converged_packings(dir, "sweep3d"))
    if (p.seed == 1 && same_pressure(p.p_target, s.reference_pressure_Pa)) {
      const fs::path out = dir / "analyze" / "3d";
      jobs.push_back(granpack_job({"analyze", "--in", p.file.string(), "--out", out.string(), "--zeta", "--alpha", "1",
                                   "--chains", "--chain-axis", "z"},
                                  out, dir / "logs" / "analyze_3d.log"));
    }
  for (const Packing& p : converged_packings(dir, "sweep2d"))
    if (p.seed == 1 && same_pressure(p.p_target, s.reference_pressure_2d_N_per_m)) {
      const fs::path out = dir / "analyze" / "2d";
      jobs.push_back(granpack_job({"analyze", "--in", p.file.string(), "--out", out.string(), "--chains", "--chain-axis", "y"},
                                  out, dir / "logs" / "analyze_2d.log"));
    }
  if (const std::optional<fs::path> packing = converged_uniaxial_packing(dir)) {
    const fs::path out = dir / "analyze" / "uniaxial";
    jobs.push_back(granpack_job({"analyze", "--in", packing->string(), "--out", out.string(), "--chains", "--chain-axis", "z"},
                                out, dir / "logs" / "analyze_uniaxial.log"));
  }
  return jobs;
}

}  // namespace

ReproduceScale reproduce_scale(const std::string& name) {
  ReproduceScale s;
  s.name = name;
  const std::vector<double> all_alphas{0.0, 0.2, 0.4, 0.6, 0.8, 1.0};
  if (name == "tiny") {  // the end-to-end test: every stage, in seconds
    s.N = s.N_2d = 150;
    s.N_finite_size = 100;
    s.pressures_Pa = {1e5, 1e6};
    s.pressures_2d_N_per_m = {20.0, 200.0};
    s.seeds = 1;
    s.alphas = {0.0, 1.0};
    s.reference_alphas = {0.0, 0.5, 1.0};
    s.dynamic_alphas = {1.0};
    s.dynamic_relative_tolerance = 1e-2;
    s.corrected_emt_curve_points = 6;
    s.N_uniaxial = 150;
    s.N_sound = 600;
    s.sound_pressures_Pa = {1e6};
    s.sound_wavelength_diameters = 6.0;
    s.note = "test scale: two pressures, one seed (no fits of Z(p), phi(p): they need three pressures); no frictional "
             "sweep (one uniaxial frictional packing, N = 150, for Fig. 11a); strain steps at alpha = 1 only, relaxed to 1e-2 of the initial unbalanced force";
  } else if (name == "quick") {  // make demo: under 10 minutes on 2 cores
    s.N = 1000;
    s.N_2d = 500;
    s.N_finite_size = 432;
    s.N_friction = 300;
    s.pressures_Pa = {1e4, 1e5, 1e6, 1e7, 1e8};
    s.pressures_2d_N_per_m = {2.0, 20.0, 200.0, 2e3, 2e4};
    s.pressures_friction_Pa = {1e4, 1e5, 1e6};
    s.N_uniaxial = 1000;
    s.N_sound = 2000;
    s.sound_pressures_Pa = {1e5, 1e6};
    s.seeds = 2;
    s.alphas = {0.0, 1.0};
    s.reference_alphas = all_alphas;
    s.dynamic_alphas = {1.0};
    s.dynamic_relative_tolerance = 1e-4;
    s.note = "quick scale: N = 1000 (2D: 500), five pressures from 10 kPa, two seeds; a small frictional sweep "
             "(Fig. 3b and the frictional moduli: N = 300, three pressures); one frictional packing under uniaxial compression (Fig. 11a: N = "
             "1000, sigma_zz = 10 kPa); sound pulses through N = 2000 long packings at two pressures; strain steps at alpha = 1 only (the paper's G(t) is at "
             "alpha = 0.2)";
  } else if (name == "paper") {  // the paper's N (docs/physics.md): hours
    s.N = s.N_2d = s.N_friction = s.N_uniaxial = 10000;
    s.N_finite_size = 432;
    s.pressures_Pa = {1e4, 3e4, 1e5, 3e5, 1e6, 3e6, 1e7, 1e8};
    s.pressures_2d_N_per_m = {2.0, 6.0, 20.0, 60.0, 200.0, 600.0, 2e3, 2e4};
    s.pressures_friction_Pa = {1e4, 1e5, 1e6, 1e7, 1e8};
    s.seeds = 3;
    s.alphas = all_alphas;
    s.reference_alphas = all_alphas;
    s.dynamic_alphas = {0.0, 0.2, 1.0};
    s.N_sound = 10000;
    s.sound_pressures_Pa = {1e5, 1e6, 1e7};
    s.sound_aspect = 16.0;
    s.note = "paper scale: N = 10000, eight pressures from 10 kPa to 100 MPa, three seeds, alpha in {0, 0.2, ..., 1}";
  } else {
    throw InputError(fmt::format("--scale '{}': allowed are quick, paper (and tiny, for the tests)", name));
  }
  return s;
}

std::vector<Stage> reproduce_stages(const ReproduceScale& s, bool has_analyze, const std::string& python,
                                    const fs::path& script) {
  std::vector<Stage> stages;
  const auto add = [&](std::string id, std::string title, bool parallel) -> Stage& {
    Stage& st = stages.emplace_back();
    st.id = std::move(id);
    st.title = std::move(title);
    st.parallel = parallel;
    return st;
  };
  const auto sweep = [&](const std::string& id, std::string title, std::size_t N, std::vector<double> pressures, int dim,
                         bool friction) {
    Stage& st = add(id, std::move(title), false);
    const long long seeds = s.seeds;
    st.jobs = [=](const fs::path& d) { return sweep_jobs(d, id, N, pressures, seeds, dim, friction); };
    st.sub_progress = [id](const fs::path& d) { return sweep_progress(d / id); };
  };
  sweep("sweep3d", "3D frictionless packings (Fig. 3a)", s.N, s.pressures_Pa, 3, false);
  sweep("sweep2d", "2D frictionless packings (Fig. 3c, Appendix E)", s.N_2d, s.pressures_2d_N_per_m, 2, false);
  sweep("finite_size", fmt::format("finite-size check, N = {} at the reference pressure", s.N_finite_size), s.N_finite_size,
        {s.reference_pressure_Pa}, 3, false);
  if (!s.pressures_friction_Pa.empty())
    sweep("sweep_friction", "3D frictional packings (Fig. 3b)", s.N_friction, s.pressures_friction_Pa, 3, true);
  if (s.N_uniaxial > 0)
    add("uniaxial", "a frictional packing under uniaxial compression (Fig. 11a)", false).jobs = [s](const fs::path& d) {
      return uniaxial_jobs(d, s);
    };
  if (s.N_sound > 0) {
    add("sound_packings", "long packings for the sound pulses", true).jobs = [s](const fs::path& d) {
      return sound_packing_jobs(d, s);
    };
    add("sound", "sound pulses through them (the velocities figure)", true).jobs = [s](const fs::path& d) {
      return sound_jobs(d, s);
    };
  }
  add("moduli", "elastic moduli by linear response (Figs. 4-7, 9, the velocities figure and the frictional moduli)", true).jobs =
      [s](const fs::path& d) { return moduli_jobs(d, s); };
  add("moduli_dynamic", "the paper's strain steps at the reference pressure (Figs. 7, 8)", false).jobs =
      [s](const fs::path& d) { return dynamic_jobs(d, s); };
  add("theory", "EMT, corrected and gap EMT, sc-EMA, single-particle relaxation (Figs. 4, 5, 7, 12)", true).jobs =
      [s](const fs::path& d) { return theory_jobs(d, s); };
  Stage& analyze = add("analyze", "zeta-network and force chains (Figs. 10, 11)", true);
  analyze.jobs = [s](const fs::path& d) { return analyze_jobs(d, s); };
  analyze.unavailable = [has_analyze] {
    return has_analyze ? std::string() : std::string("this granpack has no analyze command yet");
  };
  Stage& figures = add("figures", "figures and report (python/figures.py)", false);
  figures.python = true;
  figures.before = write_seed_tables;  // the statistics over seeds the figures read
  figures.jobs = [script](const fs::path& d) {
    // No `done` file: always redrawn, so the report shows the files as they are now.
    return std::vector<StageJob>{{{script.string(), d.string()}, d / "logs" / "figures.log", {}, false}};
  };
  figures.unavailable = [python, script] {
    if (python.empty()) return std::string("no Python interpreter with matplotlib was found at configure time");
    if (!fs::exists(script)) return fmt::format("{} is missing", script.string());
    return std::string();
  };
  return stages;
}

}  // namespace granpack

// granpack moduli: elastic moduli of an equilibrium packing.h5 (docs/physics.md
// "Elastic moduli by strain steps", docs/linear_response.md).
//   --method dynamic  the paper's strain steps (protocol/elastic_moduli.h):
//                     affine ("MD AM") and relaxed moduli of every test,
//                     +d and -d, each amplitude of --strain;
//   --method linear   the exact static response (response/linear_response.h);
//   --method both     both, with their relative difference.
// summary.json: `dynamic` / `linear` objects with K, mu, K_affine, mu_affine,
// K_over_mu, poisson, v_p, v_s (linear: C too); with several --alpha each is
// keyed by alpha ("0", "0.5", "1"). K and mu are the stress–strain (B)
// moduli, the ones a strain step measures. traces.csv: the relaxation
// traces (tension-positive stress change since the step, and G(t) =
// dsigma_ab(t) / (2d) for the simple shears). summary.json carries the
// equilibrium verdict of the packing as read (measure/equilibrium.h) and the
// response gate (measure/response_gate.h). Exit 2 for a packing without a rigid
// backbone or out of balance with fresh springs (unless --force), 1 if a
// relaxation did not converge.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "cli/checkpointer.h"
#include "cli/commands.h"
#include "cli/equilibrium_options.h"
#include "measure/measures_json.h"
#include "measure/response_gate.h"
#include "cli/run_output.h"
#include "cli/signals.h"
#include "core/error.h"
#include "core/memory_estimate.h"
#include "dynamics/integrator.h"
#include "dynamics/time_step.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "measure/packing_fraction.h"
#include "protocol/elastic_moduli.h"
#include "protocol/moduli_report.h"
#include "protocol/relaxation.h"
#include "protocol/rest_polish.h"
#include "response/linear_response.h"

namespace granpack::cli {

namespace {

using nlohmann::json;

struct ModuliOptions {
  std::string in, out, method = "dynamic";
  std::vector<double> alphas{1.0}, strains{1e-6};
  std::string tangential = "mindlin";
  double friction = kModuliFriction;
  bool force = false;
  bool no_polish = false;  // measure the linear response on the packing as given
  double max_unbalanced = 1e-4, damping = 0.0, relative_tolerance = 1e-5;
  std::uint64_t max_steps = 2000000;
  EquilibriumOptions equilibrium;
  RobustnessOptions robustness;
};

// What a checkpoint must hold to finish the run as it was started.
json options_json(const ModuliOptions& o) {
  return {{"in", std::filesystem::absolute(o.in).string()}, {"method", o.method}, {"alphas", o.alphas}, {"strains", o.strains}, {"tangential", o.tangential},
          {"friction", o.friction}, {"force", o.force}, {"no_polish", o.no_polish}, {"max_unbalanced", o.max_unbalanced}, {"damping", o.damping},
          {"relative_tolerance", o.relative_tolerance}, {"max_steps", o.max_steps}, {"equilibrium", o.equilibrium.to_json()},
          {"robustness", o.robustness.to_json()}};
}

ModuliOptions options_from(const json& j, const std::string& dir) {
  ModuliOptions o;
  o.out = dir;
  o.in = j.at("in");
  o.method = j.at("method");
  o.alphas = j.at("alphas").get<std::vector<double>>();
  o.strains = j.at("strains").get<std::vector<double>>();
  o.tangential = j.at("tangential");
  o.friction = j.at("friction");
  o.force = j.at("force");
  o.no_polish = j.at("no_polish");
  o.max_unbalanced = j.at("max_unbalanced");
  o.damping = j.at("damping");
  o.relative_tolerance = j.at("relative_tolerance");
  o.max_steps = j.at("max_steps");
  o.equilibrium.from_json(j.at("equilibrium"));
  o.robustness.from_json(j.at("robustness"));
  return o;
}

// What the polish did, or why the packing is measured as given.
void print_polish(const RestPolish& p, const std::string& skipped) {
  if (!p.applies) return;
  if (!skipped.empty()) {
    fmt::print("moduli: not polished ({}): the linear response answers for the packing as given, force ratio {:.3g} "
               "(not at rest: above {:.0e})\n", skipped, p.force_ratio_before, RestPolishSettings{}.force_tolerance);
    return;
  }
  fmt::print("moduli: polished at fixed cell for the linear response: force ratio {:.3g} -> {:.3g} ({} Newton, {} FIRE "
             "iterations, {:.1f} s), p moved by {:.2g} relative{}\n",
             p.force_ratio_before, p.force_ratio_after, p.newton_iterations, p.fire_iterations, p.seconds,
             (p.pressure_after - p.pressure_before) / p.pressure_before,
             p.converged ? "" : fmt::format(": NOT at rest, {}", p.diagnosis));
}

// The strain steps work on a few copies of the packing; the linear response
// factorises a stiffness matrix with dim translations (+ rotations, alpha >
// 0: assume them) per grain and one block per contact.
MemoryEstimate moduli_memory(const System& fresh, bool dynamic, bool linear) {
  const double n = static_cast<double>(fresh.size());
  MemoryEstimate e = 3.0 * system_memory(n, fresh.dim());
  if (!linear) return e;
  const double per_grain = fresh.dim() == 3 ? 6.0 : 3.0;
  const double contacts = static_cast<double>(fresh.last_forces().contacts);
  const double nnz = n * per_grain * (per_grain + 1.0) / 2.0 + contacts * per_grain * per_grain;
  const MemoryEstimate factor = factor_memory(n * per_grain, nnz, fresh.dim());
  return dynamic ? e + factor : system_memory(n, fresh.dim()) + factor;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string trace_rows(const std::string& test, double alpha, double d, int sign, const StrainStepResult& r) {
  // G for simple shear in plane ab: the off-diagonal entry of the strain.
  int a = -1, b = -1;
  for (int i = 0; i < 3; ++i)
    for (int k = i + 1; k < 3; ++k)
      if (r.strain(i, k) != 0.0) a = i, b = k;
  const bool simple = test.starts_with("simple") && a >= 0;
  std::string out;
  for (const auto& s : r.trace) {
    const Mat3 t = -(s.stress - r.stress_before);  // tension positive
    out += fmt::format("{},{},{},{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{}\n", alpha, d, test, sign,
                       s.step, s.time, t(0, 0), t(1, 1), t(2, 2), t(1, 2), t(0, 2), t(0, 1),
                       simple ? fmt::format("{:.10g}", t(a, b) / (2.0 * r.strain(a, b))) : "");
  }
  return out;
}

void run_moduli(const ModuliOptions& o, ResumedRun* resumed = nullptr) {
  for (double a : o.alphas)
    if (!(a >= 0.0 && a <= 1.0)) throw InputError(fmt::format("--alpha {}: must lie in [0, 1]", a));
  for (double d : o.strains)
    if (!(d > 0.0 && d <= 1e-2)) throw InputError(fmt::format("--strain {}: amplitudes must lie in (0, 1e-2]", d));
  if (!(o.relative_tolerance > 0.0 && o.relative_tolerance < 1.0))
    throw InputError(fmt::format("--relative-tolerance {}: must lie in (0, 1)", o.relative_tolerance));
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  const bool dynamic = o.method != "linear", linear = o.method != "dynamic";
  prime_forces(packing);  // the contacts the memory estimate counts
  require_memory(fmt::format("--in {} (N = {}, --method {})", o.in, packing.size(), o.method),
                 moduli_memory(packing, dynamic, linear));
  const ModuliStart start = start_moduli(packing, loaded.record, o.in,
                                         {o.equilibrium.tolerances, o.max_unbalanced, o.force, linear, o.no_polish});
  const EquilibriumVerdict& verdict = start.verdict;
  const ResponseGate& gate = start.gate;
  fmt::print("{}\n", verdict_line("moduli", verdict));
  if (gate.forced) fmt::print("moduli: --force: measured although {} fail\n", fmt::join(gate.failed_names(), ", "));
  if (start.polish) print_polish(*start.polish, start.polish_skipped);
  const double dt = start.time_step;
  json summary = moduli_summary_head(packing, start, o.in, o.method, o.alphas);
  const double phi = start.phi, rho_g = start.grain_density;

  parse_cadence(o.robustness.checkpoint_every);
  StepMonitor monitor(o.robustness.limits());

  RunOutput out(o.out, "moduli");
  std::string traces = "alpha,strain,test,sign,step,time_s,dsigma_xx,dsigma_yy,dsigma_zz,dsigma_yz,dsigma_xz,dsigma_xy,G\n";
  json dyn = json::object(), lin = json::object(), diff = json::object();
  bool all_converged = true;
  // Checkpoints (docs/robustness.md): the strain steps' own progress, and
  // what this loop had at the start of the alpha under way.
  const ScopedStepMonitor monitoring(monitor);
  const StopSignals signals;
  json options = options_json(o);
  options["input_step"] = packing.step;
  RunCheckpointer checkpoints(o.out, "moduli", parse_cadence(o.robustness.checkpoint_every), loaded.record, options, &monitor);
  std::size_t first_alpha = 0;
  ModuliResume resume;
  json context;
  const auto log_path = out.dir() / "log.jsonl";
  if (resumed) {
    context = resumed->progress.at("context");
    if (resumed->options.at("input_step") != packing.step)
      throw InputError(fmt::format("--resume {}: --in {} has changed since the run started", o.out, o.in));
    first_alpha = context.at("alpha_index");
    dyn = context.at("dynamic");
    lin = context.at("linear");
    diff = context.at("difference");
    traces = context.at("traces");
    all_converged = context.at("all_converged");
    if (std::filesystem::exists(log_path)) std::filesystem::resize_file(log_path, context.at("log_size").get<std::uintmax_t>());
    resume = {resumed->progress.at("protocol"), std::move(resumed->checkpoint.state.system), std::move(resumed->checkpoint.extras)};
    checkpoints.resumed_at(*resume.live, resumed->checkpoint.generation);
  }
  ContextSink sink(checkpoints, [&] { return context; });
  try {
    for (std::size_t alpha_index = first_alpha; alpha_index < o.alphas.size(); ++alpha_index) {
      const double alpha = o.alphas[alpha_index];
      if (!resumed || alpha_index > first_alpha)
        context = {{"alpha_index", alpha_index}, {"dynamic", dyn}, {"linear", lin}, {"difference", diff}, {"traces", traces},
                   {"all_converged", all_converged},
                   {"log_size", std::filesystem::exists(log_path) ? std::filesystem::file_size(log_path) : 0}};
      const std::string key = fmt::format("{}", alpha);
      if (dynamic) {
        ModuliSettings s;
        s.alpha = alpha;
        s.tangential = tangential_law_from_string(o.tangential, "--tangential");
        s.friction = o.friction;
        s.strains = o.strains;
        s.step.time_step = dt;
        s.step.damping = o.damping > 0.0 ? GlobalDamping{o.damping, o.damping} : default_moduli_damping(alpha, dt);
        s.step.relative_tolerance = o.relative_tolerance;
        s.step.max_steps = o.max_steps;
        const auto t0 = std::chrono::steady_clock::now();
        const ElasticModuli e = elastic_moduli(packing, s, [&](const std::string& test, double d, int sign, const StrainStepResult& r) {
          traces += trace_rows(test, alpha, d, sign, r);
          out.log({{"alpha", alpha}, {"test", test}, {"strain", d}, {"sign", sign}, {"steps", r.steps}, {"converged", r.converged},
                   {"unbalanced_after_step", r.unbalanced_after_step}, {"unbalanced_final", r.unbalanced_final},
                   {"torque_after_step", r.torque_after_step}, {"torque_final", r.torque_final}});
          out.progress(fmt::format("moduli: alpha {} d {:.1e} {} {}: {} steps{}", alpha, d, test, sign > 0 ? "+" : "-", r.steps,
                                   r.converged ? "" : " (NOT converged)"));
        }, &sink, resumed && alpha_index == first_alpha ? &resume : nullptr);
        out.end_progress();
        dyn[key] = dynamic_json(e, phi, rho_g, seconds_since(t0));
        dyn[key]["damping_per_s"] = s.step.damping.translational;
        all_converged = all_converged && e.converged;
      }
      if (linear) {
        const auto t0 = std::chrono::steady_clock::now();
        const LinearResponse r = linear_response(packing, {alpha});
        lin[key] = linear_json(r, phi, rho_g, seconds_since(t0));
        if (!r.ok()) fmt::print(stderr, "moduli: alpha {}: linear response {}: {}\n", alpha, to_string(r.status), r.message);
      }
      if (dynamic && linear) diff[key] = difference_json(dyn[key], lin[key]);
      for (const auto& [name, j] : {std::pair{"dynamic", &dyn}, std::pair{"linear", &lin}})
        if (j->contains(key))
          fmt::print("moduli: alpha {} {}: K = {:.6g}, mu = {:.6g} (affine {:.6g}, {:.6g}){}\n", alpha, name,
                     (*j)[key]["K"].is_number() ? (*j)[key]["K"].get<double>() : NAN,
                     (*j)[key]["mu"].is_number() ? (*j)[key]["mu"].get<double>() : NAN, (*j)[key]["K_affine"].get<double>(),
                     (*j)[key]["mu_affine"].get<double>(), (*j)[key]["has_negative_modulus"].get<bool>() ? " NEGATIVE modulus" : "");
    }
  } catch (const RunInterrupted& e) {
    out.end_progress();
    fmt::print("{}\n", e.what());
    return;
  } catch (const BlowUpError& e) {
    out.end_progress();
    throw BlowUpError(fmt::format("{}. The last good checkpoint is kept: {}", e.what(), checkpoints.store().state_path().string()));
  }
  const bool keyed = o.alphas.size() > 1;
  auto pick = [&](const json& j) { return keyed ? j : j.begin().value(); };
  summary.update({{"strains", o.strains}, {"relative_tolerance", o.relative_tolerance}, {"tangential_law", o.tangential},
                  {"friction_coefficient", o.friction}});
  if (dynamic) summary["dynamic"] = pick(dyn);
  if (linear) summary["linear"] = pick(lin);
  if (dynamic && linear) summary["relative_difference"] = pick(diff);
  if (dynamic) io::write_text_atomically(out.file("traces.csv"), traces);
  out.write_summary(summary);
  checkpoints.store().remove();  // the run has ended
  if (const std::optional<std::string> failure = polish_failure(start))
    throw PhysicsError(fmt::format("{} (in {}/summary.json)", *failure, o.out));
  if (!all_converged)
    throw PhysicsError(fmt::format("a strain-step relaxation did not reach its tolerance within --max-steps {} (see {}/log.jsonl); "
                                   "raise --max-steps or --damping",
                                   o.max_steps, o.out));
}

}  // namespace

void add_moduli_command(CLI::App& app) {
  auto o = std::make_shared<ModuliOptions>();
  auto* cmd = app.add_subcommand("moduli", "Elastic moduli of a packing: strain steps (paper) and/or exact linear response (docs/physics.md)");
  cmd->add_option("--in", o->in, "packing.h5 of an equilibrium state");
  cmd->add_option("--out", o->out, "output directory (summary.json, traces.csv, log.jsonl)");
  cmd->add_option("--alpha", o->alphas, "tangential stiffness scale(s) in [0, 1], e.g. 0,0.5,1")->delimiter(',');
  cmd->add_option("--method", o->method, "dynamic (strain steps), linear (exact static response) or both")
      ->check(CLI::IsMember({"dynamic", "linear", "both"}));
  cmd->add_option("--strain", o->strains, "strain amplitude(s) d of the steps, e.g. 1e-4,1e-5,1e-6")->delimiter(',');
  cmd->add_option("--tangential", o->tangential,
                  "tangential law of the strain steps (dynamic): mindlin (no slip, the paper's) or microslip "
                  "(Mindlin-Deresiewicz, Appendix A)")
      ->check(CLI::IsMember({"mindlin", "microslip"}));
  cmd->add_option("--friction-coefficient", o->friction,
                  "Coulomb mu_f during the strain steps (default 1e6: nothing slides; microslip needs a real one, e.g. 0.3)");
  cmd->add_flag("--force", o->force, "measure a packing without a rigid backbone or out of balance with fresh springs");
  cmd->add_flag("--no-polish", o->no_polish,
                "linear: measure a frictionless packing as given, not polished to rest at fixed cell first (summary.json "
                "marks it)");
  cmd->add_option("--max-unbalanced", o->max_unbalanced,
                  "largest force ratio (all grains) accepted of the packing with fresh springs (F_t = 0)");
  o->equilibrium.add_to(*cmd);
  cmd->add_option("--damping", o->damping, "global damping gamma of the relaxation [1/s] (default 2e-3 / dt, alpha = 0: 6e-4 / dt)");
  cmd->add_option("--relative-tolerance", o->relative_tolerance,
                  "relaxed when the unbalanced-force ratio is below this times its value right after the step");
  cmd->add_option("--max-steps", o->max_steps, "step budget of each relaxation");
  o->robustness.add_to(*cmd, "moduli");
  cmd->callback([o, cmd] {
    if (!o->robustness.resume.empty()) {
      RobustnessOptions::refuse_other_options(*cmd);
      ResumedRun run = read_resumable(o->robustness.resume, "moduli");
      run_moduli(options_from(run.options, o->robustness.resume), &run);
    } else if (o->in.empty() || o->out.empty()) {
      throw InputError("--in FILE and --out DIR are required (or --resume DIR to continue a stopped run)");
    } else {
      run_moduli(*o);
    }
  });
}

}  // namespace granpack::cli

// granpack moduli: elastic moduli of an equilibrium packing.h5 (docs/physics.md
// "Elastic moduli by strain steps", docs/linear_response.md).
//   --method dynamic  the paper's strain steps (protocol/strain_step_moduli.h):
//                     affine ("MD AM") and relaxed moduli of every test,
//                     +d and -d, each amplitude of --strain;
//   --method linear   the exact static response (response/linear_response.h);
//   --method both     both, with their relative difference.
// summary.json: `dynamic` / `linear` objects keyed by alpha ("0", "0.5",
// "1"; also with a single --alpha), each with K, mu, K_affine, mu_affine,
// K_over_mu, poisson, v_p, v_s (linear: C too). K and mu are the stress–strain (B)
// moduli, the ones a strain step measures. traces.csv: the relaxation
// traces (tension-positive stress change since the step, and G(t) =
// dsigma_ab(t) / (2d) for the simple shears). summary.json carries the
// equilibrium verdict of the packing as read (measure/equilibrium.h) and the
// response gate (workflow/packing_gates.h). Exit 2 for a packing without a rigid
// backbone or out of balance with fresh springs (unless --force), 1 if a
// relaxation did not converge.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <optional>

#include "cli/checkpointer.h"
#include "cli/commands.h"
#include "cli/parse_errors.h"
#include "cli/equilibrium_options.h"
#include "cli/run_output.h"
#include "cli/signals.h"
#include "core/error.h"
#include "io/atomic_write.h"
#include "io/state_file.h"
#include "workflow/moduli_job.h"
#include "workflow/packing_gates.h"

namespace granpack::cli {

namespace {

using nlohmann::json;

struct ModuliOptions {
  std::string in, out;
  ModuliRequest request;
  bool alphas_given = false;  // --alpha on the command line (own springs refuse another alpha than the law's)
  bool force = false;
  bool no_polish = false;  // measure the linear response on the packing as given
  double max_unbalanced = ModuliStartSettings{}.max_unbalanced;
  EquilibriumOptions equilibrium;
  RobustnessOptions robustness;
};

// What a checkpoint must hold to finish the run as it was started (--out is the directory resumed).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ModuliOptions, in, request, alphas_given, force, no_polish, max_unbalanced,
                                                equilibrium, robustness)

json options_json(ModuliOptions o) {
  o.in = std::filesystem::absolute(o.in).string();
  return o;
}

ModuliOptions options_from(const json& j, const std::string& dir) {
  auto o = j.get<ModuliOptions>();
  o.out = dir;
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

void run_moduli(ModuliOptions o, ResumedRun* resumed = nullptr) {
  o.request.validate();
  RunOutput out(o.out, "moduli", resumed ? LogStart::Continued : LogStart::Fresh);
  io::LoadedState loaded = io::read_state_file(o.in);
  System& packing = loaded.system;
  require_moduli_memory(packing, o.in, o.request);  // also primes the static forces
  o.request = resolve_springs(o.request, packing, o.alphas_given);  // concrete, as the checkpoint stores it
  const ModuliRequest& request = o.request;
  ModuliStartSettings settings;
  settings.tolerances = o.equilibrium.tolerances;
  settings.own_springs = request.springs == "own";
  settings.max_unbalanced = o.max_unbalanced;
  settings.force = o.force;
  settings.linear = request.linear();
  settings.no_polish = o.no_polish;
  const ModuliStart start = start_moduli(packing, loaded.record, o.in, settings);
  if (settings.own_springs)
    fmt::print("moduli: the packing's own springs (held by friction: its stored tangential forces, mu_f = {})\n",
               packing.law().friction);
  fmt::print("{}\n", verdict_line("moduli", start.verdict));
  if (start.gate.forced) fmt::print("moduli: --force: measured although {} fail\n", fmt::join(start.gate.failed_names(), ", "));
  if (start.polish) print_polish(*start.polish, start.polish_skipped);
  json summary = moduli_summary_head(packing, start, o.in, request.method, request.alphas);

  parse_cadence(o.robustness.checkpoint_every);
  StepMonitor monitor(o.robustness.limits());
  const ScopedStepMonitor monitoring(monitor);
  const StopSignals signals;
  json options = options_json(o);
  options["input_step"] = packing.step;
  RunCheckpointer checkpoints(o.out, "moduli", parse_cadence(o.robustness.checkpoint_every), loaded.record, options);
  // Checkpoints (docs/robustness.md) also hold how long log.jsonl was at
  // the start of the alpha under way: a resumed run cuts it back to that.
  const auto log_path = out.dir() / "log.jsonl";
  std::optional<ModuliLoopResume> resume;
  if (resumed) {
    if (resumed->options.at("input_step") != packing.step)
      throw InputError(fmt::format("--resume {}: --in {} has changed since the run started", o.out, o.in));
    resume = moduli_loop_resume(resumed->progress, std::move(resumed->checkpoint.state.system),
                                std::move(resumed->checkpoint.extras));
    if (std::filesystem::exists(log_path)) std::filesystem::resize_file(log_path, resume->caller.at("log_size").get<std::uintmax_t>());
    checkpoints.resumed_at(*resume->steps.live, resumed->checkpoint.generation);
  }
  ModuliReporter report;
  report.step = [&](const json& record, const std::string& line) {
    out.log(record);
    out.progress(line);
  };
  report.note = [&](const std::string& line) {
    out.end_progress();
    fmt::print("{}\n", line);
  };
  report.context = [&] {
    return json{{"log_size", std::filesystem::exists(log_path) ? std::filesystem::file_size(log_path) : 0}};
  };
  ModuliTally tally;
  try {
    tally = measure_moduli(packing, request, start, report, &checkpoints, resume ? &*resume : nullptr);
  } catch (const RunInterrupted& e) {
    out.end_progress();
    fmt::print("{}\n", e.what());
    return;
  } catch (const BlowUpError& e) {
    out.end_progress();
    throw BlowUpError(fmt::format("{}. The last good checkpoint is kept: {}", e.what(), checkpoints.store().state_path().string()));
  }
  summary.update(moduli_results_json(request, tally));
  if (request.dynamic()) io::write_text_atomically(out.file("traces.csv"), tally.traces);
  out.write_summary(summary);
  checkpoints.store().remove();  // the run has ended
  if (const std::optional<std::string> failure = polish_failure(start))
    throw PhysicsError(fmt::format("{} (in {}/summary.json)", *failure, o.out));
  if (!tally.all_converged)
    throw PhysicsError(fmt::format("a strain-step relaxation did not reach its tolerance within --max-steps {} (see {}/log.jsonl); "
                                   "raise --max-steps or --damping",
                                   request.max_steps, o.out));
}

}  // namespace

void add_moduli_command(CLI::App& app) {
  auto o = std::make_shared<ModuliOptions>();
  auto* cmd = app.add_subcommand("moduli", "Elastic moduli of a packing: strain steps (paper) and/or exact linear response (docs/physics.md)");
  cmd->add_option("--in", o->in, "packing.h5 of an equilibrium state");
  cmd->add_option("--out", o->out, "output directory (summary.json, log.jsonl; the strain steps also traces.csv)");
  add_number_list(*cmd, "--alpha", o->request.alphas,
                  "tangential stiffness scale(s) in [0, 1] of fresh springs, e.g. 0,0.5,1 (default 1; own springs: the law's)");
  cmd->add_option("--springs", o->request.springs, springs_choices)
      ->check(CLI::IsMember({"auto", "fresh", "own"}))
      ->capture_default_str();
  cmd->add_option("--method", o->request.method,
                  "dynamic (strain steps, the paper's), linear (exact static response) or both (default dynamic; "
                  "granpack.moduli in Python defaults to linear at alpha 0,1)")
      ->check(CLI::IsMember({"dynamic", "linear", "both"}));
  add_number_list(*cmd, "--strain", o->request.strains, "strain amplitude(s) d of the steps, e.g. 1e-4,1e-5,1e-6 (default 1e-6)");
  cmd->add_option("--tangential", o->request.tangential,
                  "tangential law of the strain steps (dynamic): mindlin (no slip, the paper's) or microslip "
                  "(Mindlin-Deresiewicz, Appendix A)")
      ->check(CLI::IsMember({"mindlin", "microslip"}));
  cmd->add_option("--friction-coefficient", o->request.friction,
                  "Coulomb mu_f during the strain steps (default 1e6: nothing slides; microslip needs a real one, e.g. 0.3)");
  cmd->add_flag("--at-own-friction", o->request.at_own_friction,
                "dynamic, own springs: also the strain steps at the packing's own mu_f, counting the contacts that slide "
                "(slow: sliding contacts creep)");
  cmd->add_flag("--force", o->force, "measure a packing without a rigid backbone or out of balance with fresh springs");
  cmd->add_flag("--no-polish", o->no_polish,
                "linear: measure a frictionless packing as given, not polished to rest at fixed cell first (summary.json "
                "marks it)");
  cmd->add_option("--max-unbalanced", o->max_unbalanced,
                  "largest force ratio (all grains) accepted of the packing with fresh springs (F_t = 0)");
  o->equilibrium.add_to(*cmd);
  cmd->add_option("--damping", o->request.damping, "global damping gamma of the relaxation [1/s] (default 2 omega_min, the critical damping of the network's slowest mode; the step is 0.2 / omega_max: docs/physics.md \"Time step and damping of the strain-step relaxation\")");
  cmd->add_option("--relative-tolerance", o->request.relative_tolerance,
                  "relaxed when the unbalanced-force ratio is below this times its value right after the step");
  cmd->add_option("--max-steps", o->request.max_steps, "step budget of each relaxation")
      ->transform(whole_number())
      ->capture_default_str();
  o->robustness.add_to(*cmd, "moduli");
  cmd->callback([o, cmd] {
    o->alphas_given = cmd->count("--alpha") > 0;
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

#include "workflow/moduli_job.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <optional>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "dynamics/integrator.h"
#include "workflow/option_names.h"
#include "protocol/relaxation_schedule.h"
#include "protocol/strain_step.h"
#include "workflow/packing_gates.h"

namespace granpack {

using nlohmann::json;

const char* const moduli_traces_header =
    "alpha,strain,test,sign,step,time_s,dsigma_xx,dsigma_yy,dsigma_zz,dsigma_yz,dsigma_xz,dsigma_xy,G\n";

namespace {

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

// How a relaxation's time step and damping were chosen (relaxation_schedule.h).
json schedule_json(const RelaxationSchedule& s) {
  return {{"time_step_s", s.time_step},
          {"damping_per_s", s.damping.translational},
          {"damping_rule", s.damping_rule},
          {"omega_max_rad_s", s.omega_max},
          {"omega_max_source", s.omega_max_source},
          {"omega_min_rad_s", s.omega_min ? json(*s.omega_min) : json(nullptr)},
          {"force_ratio_floor", s.force_floor},
          {"stress_floor_pa", s.stress_floor},
          {"wall_s", s.seconds}};  // the spectrum's
}

double number_or_nan(const json& j, const char* key) { return j[key].is_number() ? j[key].get<double>() : NAN; }

std::string result_line(double alpha, const char* method, const json& j) {
  return fmt::format("moduli: alpha {} {}: K = {:.6g}, mu = {:.6g} (affine {:.6g}, {:.6g}){}", alpha, method,
                     number_or_nan(j, "K"), number_or_nan(j, "mu"), number_or_nan(j, "K_affine"), number_or_nan(j, "mu_affine"),
                     j["has_negative_modulus"].get<bool>() ? " NEGATIVE modulus" : "");
}

// The strain steps work on a few copies of the packing; the linear response
// solves with a stiffness matrix with dim translations (+ rotations, alpha >
// 0: assume them) per grain and one block per contact: by Cholesky, or by
// conjugate gradients where the factor does not fit (response/
// linear_response.h), or with the packing's own springs by UMFPACK's LU,
// which keeps both triangles and its frontal work: 3.5 times the Cholesky
// factor's estimate, as measured at N = 3000 and 10^4
// (bench/results/2026-12-25-frictional-moduli.md).
constexpr double kLuOverCholesky = 3.5;
MemoryEstimate moduli_memory(const System& fresh, bool dynamic, bool linear, bool lu) {
  const double n = static_cast<double>(fresh.size());
  MemoryEstimate e = 3.0 * system_memory(n, fresh.dim());
  if (!linear) return e;
  const double per_grain = fresh.dim() == 3 ? 6.0 : 3.0;
  const double contacts = static_cast<double>(fresh.last_forces().contacts);
  const double nnz = n * per_grain * (per_grain + 1.0) / 2.0 + contacts * per_grain * per_grain;
  const MemoryEstimate cholesky = factor_memory(n * per_grain, nnz, fresh.dim());
  const MemoryEstimate cg = conjugate_gradient_memory(n * per_grain, nnz);
  const MemoryEstimate factor = lu ? kLuOverCholesky * cholesky : (cg.bytes < cholesky.bytes ? cg : cholesky);
  return dynamic ? e + factor : system_memory(n, fresh.dim()) + factor;
}

}  // namespace

void require_moduli_memory(System& packing, const std::string& file, const ModuliRequest& request) {
  prime_forces(packing);  // the contacts the memory estimate counts
  const bool lu = resolve_springs(request.springs, packing, {}) == Springs::own;
  require_memory(fmt::format("{} (N = {}, {})", option_value("in", file), packing.size(), option_value("method", request.method)),
                 moduli_memory(packing, request.dynamic(), request.linear(), lu));
}

void ModuliRequest::validate() const {
  if (method != "dynamic" && method != "linear" && method != "both")
    throw InputError(fmt::format("{}: must be dynamic, linear or both", option_value("method", method)));
  require_springs_name(springs);
  if (alphas.empty()) throw InputError(option("alpha") + ": give at least one tangential stiffness scale in [0, 1]");
  for (double a : alphas)
    if (!(a >= 0.0 && a <= 1.0)) throw InputError(fmt::format("{}: must lie in [0, 1]", option_value("alpha", a)));
  if (!dynamic()) return;
  if (strains.empty()) throw InputError(option("strain") + ": give at least one amplitude");
  for (double d : strains)
    if (!(d > 0.0 && d <= 1e-2)) throw InputError(fmt::format("{}: amplitudes must lie in (0, 1e-2]", option_value("strain", d)));
  if (tangential_law_from_string(tangential, option("tangential")) == TangentialLaw::None)
    throw InputError(fmt::format("{}: the strain steps' tangential law is mindlin or microslip (frictionless moduli: {})",
                                 option_value("tangential", tangential), option_value("alpha", 0)));
  if (!(friction > 0.0))
    throw InputError(fmt::format("{}: must be > 0", option_value("friction-coefficient", friction)));
  if (!(damping >= 0.0) || !std::isfinite(damping))
    throw InputError(fmt::format("{}: must be >= 0 [1/s] (0: the default)", option_value("damping", damping)));
  if (!(relative_tolerance > 0.0 && relative_tolerance < 1.0))
    throw InputError(fmt::format("{}: must lie in (0, 1)", option_value("relative-tolerance", relative_tolerance)));
  if (max_steps == 0) throw InputError(option_value("max-steps", 0) + ": the step budget must be at least one step");
}

ModuliRequest resolve_springs(ModuliRequest r, const System& packing, bool alphas_given) {
  r.validate();
  r.springs = to_string(resolve_springs(r.springs, packing, alphas_given ? r.alphas : std::vector<double>{}));
  if (r.springs == "fresh") {
    if (r.at_own_friction)
      throw InputError(fmt::format("{}: the strain steps at the packing's own mu_f keep its own springs, and these are fresh "
                                   "({})",
                                   option_flag("at-own-friction"), option_value("springs", "fresh")));
    return r;
  }
  const ContactLaw& law = packing.law();
  r.alphas = {law.alpha};
  r.tangential = to_string(law.tangential);
  return r;
}

ModuliLoopResume moduli_loop_resume(const json& progress, System live, std::map<std::string, System> extras) {
  const json& context = progress.at("context");
  return {context.at("tally").get<ModuliTally>(), {progress.at("protocol"), std::move(live), std::move(extras)}, context.at("caller")};
}

ModuliTally measure_moduli(const System& packing, const ModuliRequest& r, const ModuliStart& start, const ModuliReporter& report,
                           CheckpointSink* sink, ModuliLoopResume* resume) {
  r.validate();
  if (r.springs == "auto") throw std::logic_error("measure_moduli: the request's springs are not resolved (resolve_springs)");
  const bool own = r.springs == "own";
  // The passes: each alpha; with own springs, the strain steps once more at the packing's mu_f.
  struct Pass {
    double alpha;
    bool own_friction;
  };
  std::vector<Pass> passes;
  for (double alpha : r.alphas) {
    passes.push_back({alpha, false});
    if (own && r.dynamic() && r.at_own_friction) passes.push_back({alpha, true});
  }
  ModuliTally tally = resume ? resume->tally : ModuliTally{};
  if (!resume) tally.traces = moduli_traces_header;
  json at_alpha_start = tally, caller = resume ? resume->caller : json();
  std::optional<ContextSink> with_context;
  if (sink) with_context.emplace(*sink, [&] { return json{{"tally", at_alpha_start}, {"caller", caller}}; });
  for (std::size_t index = tally.alpha_index; index < passes.size(); ++index) {
    const bool resuming = resume && index == resume->tally.alpha_index;
    tally.alpha_index = index;
    if (!resuming) {
      at_alpha_start = tally;
      caller = report.context ? report.context() : json();
    }
    const double alpha = passes[index].alpha;
    const bool own_friction = passes[index].own_friction;
    const std::string key = fmt::format("{}", alpha);
    const std::string label = own_friction ? fmt::format("{} mu_f {}", alpha, packing.law().friction) : fmt::format("{}", alpha);
    if (r.dynamic()) {
      const auto t0 = std::chrono::steady_clock::now();  // the spectrum of the schedule counts too
      ModuliSettings s;
      s.alpha = alpha;
      s.tangential = tangential_law_from_string(r.tangential, option("tangential"));
      s.friction = own_friction ? packing.law().friction : r.friction;
      s.own_springs = own;
      s.strains = r.strains;
      const RelaxationSchedule schedule = relaxation_schedule(
          moduli_state(packing, ModuliLaw{.alpha = alpha, .tangential = s.tangential, .own_springs = own}), alpha, r.damping);
      apply_schedule(schedule, s.step);
      s.step.relative_tolerance = r.relative_tolerance;
      s.step.max_steps = r.max_steps;
      const ElasticModuli e = elastic_moduli(
          packing, s,
          [&](const std::string& test, double d, int sign, const StrainStepResult& step) {
            if (!own_friction) tally.traces += trace_rows(test, alpha, d, sign, step);
            if (report.step)
              report.step({{"alpha", alpha}, {"friction_coefficient", s.friction}, {"test", test}, {"strain", d},
                           {"sign", sign}, {"steps", step.steps}, {"converged", step.converged},
                           {"unbalanced_after_step", step.unbalanced_after_step}, {"unbalanced_final", step.unbalanced_final},
                           {"torque_after_step", step.torque_after_step}, {"torque_final", step.torque_final},
                           {"mobilised_before", step.mobilised_before}, {"mobilised_after", step.mobilised_after}},
                          fmt::format("moduli: alpha {} d {:.1e} {} {}: {} steps{}", label, d, test, sign > 0 ? "+" : "-",
                                      step.steps, step.converged ? "" : " (NOT converged)"));
          },
          with_context ? &*with_context : nullptr, resuming ? &resume->steps : nullptr);
      json& into = own_friction ? tally.dynamic_own_friction[key] : tally.dynamic[key];
      into = dynamic_json(e, start.phi, start.grain_density, seconds_since(t0));
      into["relaxation"] = schedule_json(schedule);
      into["relaxation"]["stress_window_steps"] = s.step.stress_window;
      into["friction_coefficient"] = s.friction;
      tally.all_converged = tally.all_converged && e.converged;
      if (report.note) {
        report.note(result_line(alpha, own_friction ? "dynamic at the packing's mu_f" : "dynamic", into));
        const AmplitudeResult& headline = e.main();
        if (headline.plus_minus_difference > s.window_tolerance)
          report.note(fmt::format("moduli: alpha {}: +d and -d differ by {:.2g} % at d = {:g}: {}", label,
                                  100.0 * headline.plus_minus_difference, headline.strain,
                                  own_friction ? "contacts at the Coulomb limit slide under one sign and stick under the other"
                                               : fmt::format("the steps leave the linear regime at this pressure; smaller "
                                                             "amplitudes ({}) show where the moduli stop depending on d",
                                                             option("strain"))));
      }
    }
    if (r.linear() && !own_friction) {
      const auto t0 = std::chrono::steady_clock::now();
      LinearResponseOptions lo;
      lo.springs = own ? Springs::own : Springs::fresh;
      lo.alpha = alpha;
      const LinearResponse lr = linear_response(packing, lo);
      tally.linear[key] = linear_json(lr, start.phi, start.grain_density, seconds_since(t0));
      if (report.note) {
        if (!lr.ok()) report.note(fmt::format("moduli: alpha {}: linear response {}: {}", alpha, to_string(lr.status), lr.message));
        report.note(result_line(alpha, "linear", tally.linear[key]));
        if (lr.ok() && !lr.sliding_message.empty() && lr.sliding_message != "ok")
          report.note(fmt::format("moduli: alpha {}: with its {} mobilised contacts sliding: {}", alpha, lr.mobilised_contacts,
                                  lr.sliding_message));
      }
    }
    if (r.dynamic() && r.linear() && !own_friction) tally.difference[key] = difference_json(tally.dynamic[key], tally.linear[key]);
  }
  tally.alpha_index = passes.size();
  return tally;
}

json moduli_results_json(const ModuliRequest& r, const ModuliTally& tally) {
  json j{{"strains", r.strains},
         {"relative_tolerance", r.relative_tolerance},
         {"tangential_law", r.tangential},
         {"friction_coefficient", r.friction},
         {"springs", r.springs}};
  if (r.dynamic()) j["dynamic"] = tally.dynamic;
  if (r.dynamic() && r.at_own_friction) j["dynamic_own_friction"] = tally.dynamic_own_friction;
  if (r.linear()) j["linear"] = tally.linear;
  if (r.dynamic() && r.linear()) j["relative_difference"] = tally.difference;
  return j;
}

}  // namespace granpack

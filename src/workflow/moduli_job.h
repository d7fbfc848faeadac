// The moduli of a packing at a list of alphas, by strain steps, the exact
// linear response or both, as `granpack moduli` runs them and
// granpack.moduli returns them (docs/physics.md "Elastic moduli by strain
// steps", docs/linear_response.md). The results are keyed by alpha ("0",
// "0.5", "1") always, one alpha or several. The loop over alphas is
// checkpointed: what it has measured so far travels as the context of the
// strain steps' own progress (io/checkpoint_sink.h), so a resumed run
// continues inside the alpha it stopped in.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "protocol/strain_step_moduli.h"
#include "workflow/moduli_report.h"

namespace granpack {

struct ModuliRequest {
  std::string method = "dynamic";  // dynamic (strain steps) | linear | both
  // fresh (F_t = 0, the paper's case), own (the packing's own springs: a
  // packing held by friction) or auto: own where the packing is held by
  // friction (workflow/packing_gates.h), else fresh. resolve_springs makes it concrete.
  std::string springs = "auto";
  std::vector<double> alphas{1.0};
  std::vector<double> strains{1e-6};  // dynamic: the step amplitudes d
  std::string tangential = "mindlin";  // dynamic: mindlin | microslip
  double friction = kModuliFriction;   // dynamic: Coulomb mu_f during the steps
  double damping = 0.0;                // dynamic: gamma [1/s]; 0: default_moduli_damping
  double relative_tolerance = 1e-5;    // dynamic: relaxed at this fraction of the force ratio after the step
  std::uint64_t max_steps = 2000000;   // dynamic: budget of each relaxation
  // dynamic, own springs: after the stick steps (mu_f = friction), the same
  // steps at the packing's own mu_f, where contacts at the Coulomb limit
  // slide. Not by default: the sliding contacts creep, and the relaxations
  // take 50-100 times longer (bench/results/2026-12-25-frictional-moduli.md).
  bool at_own_friction = false;

  bool dynamic() const { return method != "linear"; }
  bool linear() const { return method != "dynamic"; }
  void validate() const;  // InputError naming the option
};

// As a checkpoint stores it (the keys are the members' names; one written
// before `springs` reads it as auto, which is fresh for the packings such
// runs could measure without --force).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ModuliRequest, method, springs, alphas, strains, tangential, friction, damping,
                                                relative_tolerance, max_steps, at_own_friction)

// The request made concrete for `packing`: springs auto -> own where it is
// held by friction, else fresh; with own springs, alpha is the law's (an
// explicit other one, `alphas_given`, is refused: fresh springs take any
// alpha) and so is the tangential law of the strain steps, whose mu_f is
// the request's (large: the stick response) and, with at_own_friction, in
// a second pass the packing's own (refused with fresh springs).
ModuliRequest resolve_springs(ModuliRequest request, const System& packing, bool alphas_given);

// Gives `packing` (read from `file`) its static forces with the stored
// history and refuses (InputError naming --in, core/memory_estimate.h) a
// request whose strain steps or factorisation (Cholesky; LU for a packing
// measured with its own springs) would not fit in memory.
void require_moduli_memory(System& packing, const std::string& file, const ModuliRequest& request);

// What the loop has measured: keyed by alpha.
struct ModuliTally {
  std::size_t alpha_index = 0;  // the pass under way (an alpha; with own springs, then its second, sliding pass)
  nlohmann::json dynamic = nlohmann::json::object(), linear = nlohmann::json::object(),
                 difference = nlohmann::json::object(),  // (dynamic - linear) / |linear|
      dynamic_own_friction = nlohmann::json::object();   // own springs: the strain steps at the packing's mu_f
  std::string traces;  // traces.csv's rows (moduli_traces_header)
  bool all_converged = true;  // every strain-step relaxation reached its tolerance
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ModuliTally, alpha_index, dynamic, linear, difference, dynamic_own_friction, traces,
                                                all_converged)

// traces.csv's header: the tension-positive stress change since each step,
// and G(t) = dsigma_ab(t) / (2d) for the simple shears.
extern const char* const moduli_traces_header;

struct ModuliReporter {
  // Each strain step: a log record and a status line.
  std::function<void(const nlohmann::json& record, const std::string& line)> step;
  // Each alpha's result, and a linear response that failed: a line for people.
  std::function<void(const std::string& line)> note;
  // The caller's own part of a checkpoint's context (e.g. its log's size).
  std::function<nlohmann::json()> context;
};

// A checkpointed loop to continue: the tally at the start of the alpha
// under way, the strain steps' progress, and the caller's context.
struct ModuliLoopResume {
  ModuliTally tally;
  ModuliResume steps;
  nlohmann::json caller;
};
// From a checkpoint's progress ({"context", "protocol"}) and its live state.
ModuliLoopResume moduli_loop_resume(const nlohmann::json& progress, System live, std::map<std::string, System> extras);

// Measures `packing` (as start_moduli left it) at every alpha of the
// request, from the start or from `resume`.
ModuliTally measure_moduli(const System& packing, const ModuliRequest& request, const ModuliStart& start,
                           const ModuliReporter& report = {}, CheckpointSink* sink = nullptr,
                           ModuliLoopResume* resume = nullptr);

// The report's results: strains, tolerances and laws of the request, and
// "dynamic", "linear" and "relative_difference" keyed by alpha.
nlohmann::json moduli_results_json(const ModuliRequest& request, const ModuliTally& tally);

}  // namespace granpack

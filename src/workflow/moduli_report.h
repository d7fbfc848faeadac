// The moduli of a packing as `granpack moduli` reports them and
// granpack.moduli returns them (docs/physics.md "Elastic moduli by strain
// steps", docs/linear_response.md): K and mu (the stress-strain B moduli)
// with what follows from them, the Voigt tensors, and each method's
// diagnostics.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/state_file.h"
#include "measure/recorded_verdict.h"
#include "workflow/packing_gates.h"
#include "protocol/strain_step_moduli.h"
#include "protocol/rest_polish.h"
#include "response/linear_response.h"

namespace granpack {

// Rows of a Voigt matrix.
nlohmann::json matrix_json(const VoigtMatrix& M);
nlohmann::json moduli_json(const Moduli& relaxed, const Moduli& affine, int dim, double phi, double rho_g);
nlohmann::json dynamic_json(const ElasticModuli& e, double phi, double rho_g, double wall);
nlohmann::json linear_json(const LinearResponse& r, double phi, double rho_g, double wall);
// (dynamic - linear) / |linear| of K, mu and the affine moduli.
nlohmann::json difference_json(const nlohmann::json& dynamic, const nlohmann::json& linear);
// `skipped`: why a polish that applies was not run ("" when it ran).
nlohmann::json polish_json(const RestPolish& p, const std::string& skipped);


// What both methods do before they measure (docs/linear_response.md): the
// static forces with the stored history, the verdict, the response gate
// (a rigid backbone, balance with the springs measured; refused unless `force`),
// the time step, and for the linear response a polish to rest at fixed
// cell of a frictionless packing, unless `no_polish` or there is no
// backbone (then the packing is measured as given, and it says so).
struct ModuliStart {
  PackingMeasures measures;
  EquilibriumVerdict verdict;
  ResponseGate gate;
  double time_step = 0.0;  // [s]: the packing's, or the paper's rule with a = 0.1
  std::optional<RestPolish> polish;  // with the linear response
  std::string polish_skipped;        // why a polish that applies was not run ("" when it ran)
  double phi = 0.0, grain_density = 0.0;
};

struct ModuliStartSettings {
  EquilibriumTolerances tolerances;
  bool own_springs = false;  // the packing's own springs (a packing held by friction), else fresh
  double max_unbalanced = 1e-4;
  bool force = false;
  bool linear = true;     // polish for the linear response
  bool no_polish = false;
  std::string no_polish_name = "--no-polish";  // how the caller spells no_polish, for the record
};

ModuliStart start_moduli(System& packing, const io::RunRecord& record, const std::string& file, const ModuliStartSettings& s);

// The head of a moduli report, for the packing as start_moduli left it:
// input, N, dim, phi, p (with fresh springs), method, alphas, the verdict,
// the time step, units, the response gate and the polish.
nlohmann::json moduli_summary_head(const System& packing, const ModuliStart& start, const std::string& file,
                                   const std::string& method, const std::vector<double>& alphas);

// The failed polish, as the error the caller raises after writing its outputs (none if it came to rest or did not apply).
std::optional<std::string> polish_failure(const ModuliStart& start);

}  // namespace granpack

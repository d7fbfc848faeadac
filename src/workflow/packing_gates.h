// What the commands require of a packing before they measure it.
//
// `modes` and `sound` (judge_packing): mechanical equilibrium by the one
// verdict (measure/recorded_verdict.h); a packing not at equilibrium is
// refused (NotAtEquilibrium, exit 2) unless --force.
//
// `moduli` and `analyze --zeta` (check_response_gate) require of a packing before they
// measure its response to a strain: a rigid backbone (the verdict's
// backbone_fraction and Z_nonrattler: without one the response is singular
// or a few loose clusters) and force balance of the state the response
// starts from, the packing with fresh springs (F_t = 0), whose force ratio
// (all grains) must be at most --max-unbalanced. A packing that fails is
// refused (InputError, exit 2) with each failed criterion, its value and
// its limit, unless --force; a forced run records what it was let past.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "measure/recorded_verdict.h"

namespace granpack {

struct ResponseGate {
  EquilibriumCriterion fresh_springs;         // "force_ratio_fresh_springs"
  std::vector<EquilibriumCriterion> failed;  // the criteria above that fail
  bool forced = false;                       // failed, and let past by --force
  std::vector<std::string> failed_names() const;
};

// input: the --in file; fresh_spring_ratio: the force ratio of
// moduli_state(packing, 0); use: what needs the balance (for the message).
// Throws InputError when a criterion fails and force is false.
ResponseGate check_response_gate(const std::string& input, const EquilibriumVerdict& verdict, double fresh_spring_ratio,
                                 double max_unbalanced, bool force, const std::string& use);

// {"fresh_springs": criterion_json, "forced": bool, "forced_past": [names]}
nlohmann::json response_gate_json(const ResponseGate& gate);

struct JudgedPacking {
  PackingMeasures measures;
  EquilibriumVerdict verdict;
  bool forced = false;  // not at equilibrium, and measured anyway
};

// What `modes` and `sound` do first: the static forces with the stored
// history (prime_forces), the measures and the verdict. Unless `force`, a
// packing not at equilibrium is refused (NotAtEquilibrium, naming `file`,
// the failed criteria and `why` it matters).
JudgedPacking judge_packing(System& packing, const io::RunRecord& record, const std::string& file,
                            const EquilibriumTolerances& tolerances, bool force, const std::string& why);

// {"input", "equilibrium", "forced", "pressure"}: the head of a report.
nlohmann::json judged_packing_json(const std::string& file, const JudgedPacking& judged);

}  // namespace granpack

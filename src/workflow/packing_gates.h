// What the commands require of a packing before they measure it.
//
// `modes` and `sound` (judge_packing): mechanical equilibrium by the one
// verdict (measure/recorded_verdict.h); a packing not at equilibrium is
// refused (NotAtEquilibrium, exit 2) unless --force.
//
// `moduli` and `analyze --zeta` (check_response_gate) require of a packing before they
// measure its response to a strain: a rigid backbone (the verdict's
// backbone_fraction and Z_nonrattler: without one the response is singular
// or a few loose clusters) and balance of the state the response starts
// from, at most --max-unbalanced (all grains):
//   fresh springs (the paper's case: F_t = 0): the force ratio of the
//     packing with its tangential forces removed;
//   own springs (a packing held by friction): the force and torque ratios
//     of the packing as it is, with its own tangential forces.
// A packing that fails is refused (NotAtEquilibrium, exit 2) with each
// failed criterion, its value and its limit, and advice that works for it
// (a packing held by friction that fails with fresh springs is told to use
// its own), unless --force; a forced run records what it was let past.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/system.h"
#include "measure/recorded_verdict.h"
#include "response/stiffness.h"

namespace granpack {

// --springs (Python springs=): "auto", "fresh" or "own"; InputError naming the option otherwise.
void require_springs_name(const std::string& springs);
// What the three mean, for --help and the docstrings.
extern const char* const springs_choices;

// The springs a linear measurement of `packing` uses: "auto" is own for a
// packing held by friction (measure/contacts.h), else fresh. Own springs
// need a law with a tangential part and take its alpha: `alphas_given`
// (empty: none given) must then be that one alpha. InputError naming the
// option otherwise.
Springs resolve_springs(const std::string& requested, const System& packing, const std::vector<double>& alphas_given);

struct ResponseGate {
  bool own_springs = false;
  // fresh: "force_ratio_fresh_springs"; own: "force_ratio_own_springs", "torque_ratio_own_springs"
  std::vector<EquilibriumCriterion> balance;
  std::vector<EquilibriumCriterion> failed;  // the criteria that fail (backbone and balance)
  bool forced = false;                       // failed, and let past by --force
  std::vector<std::string> failed_names() const;
};

// input: the --in file; `packing`: as read, static forces primed; use:
// what needs the balance (for the message); held_by_friction_advice: what
// to tell a packing held by friction that fails with fresh springs. Throws
// NotAtEquilibrium when a criterion fails and force is false.
ResponseGate check_response_gate(const std::string& input, const System& packing, const EquilibriumVerdict& verdict,
                                 bool own_springs, double max_unbalanced, bool force, const std::string& use,
                                 const std::string& held_by_friction_advice);

// {"springs": "fresh" | "own", "fresh_springs" | "own_springs": {criteria}, "forced": bool, "forced_past": [names]}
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

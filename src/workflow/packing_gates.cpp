#include "workflow/packing_gates.h"

#include <fmt/format.h>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "measure/contacts.h"
#include "measure/measures_json.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"
#include "workflow/option_names.h"

namespace granpack {

bool held_by_friction(const System& packing) {
  if (!packing.law().has_tangential()) return false;
  for (const ContactRecord& c : contact_records(packing))
    if (c.tangential_force.squaredNorm() > 0.0) return true;
  return false;
}

ResponseGate check_response_gate(const std::string& input, const System& packing, const EquilibriumVerdict& verdict,
                                 bool own_springs, double max_unbalanced, bool force, const std::string& use,
                                 const std::string& held_by_friction_advice) {
  ResponseGate gate;
  gate.own_springs = own_springs;
  const auto criterion = [&](const char* name, double value) {
    gate.balance.push_back({name, value, max_unbalanced, true, value <= max_unbalanced});  // NaN and infinity (no contacts) fail
  };
  if (own_springs) {
    const BalanceRatios own = current_balance(packing);
    criterion("force_ratio_own_springs", own.force);
    criterion("torque_ratio_own_springs", own.torque);
  } else {
    criterion("force_ratio_fresh_springs", current_unbalanced_force_ratio(moduli_state(packing, 0.0)));
  }
  std::string failed;  // each failed criterion with its value and where its limit comes from
  auto fail = [&](const EquilibriumCriterion& c, const char* limit) {
    gate.failed.push_back(c);
    failed += fmt::format("{}{} = {:.4g} (must be {} {:.4g}, {})", failed.empty() ? "" : "; ", c.name, c.value,
                          c.at_most ? "<=" : ">=", c.limit, limit);
  };
  const std::string backbone_floor = option("backbone-floor"), max_unbalanced_option = option("max-unbalanced");
  for (const auto& [name, limit] : {std::pair{"backbone_fraction", backbone_floor.c_str()},
                                    std::pair{"Z_nonrattler", "the isostatic floor, docs/preparation.md"}})
    if (const EquilibriumCriterion* c = verdict.find(name); c && !c->ok) fail(*c, limit);
  bool unbalanced = false;
  for (const EquilibriumCriterion& c : gate.balance)
    if (!c.ok) {
      fail(c, max_unbalanced_option.c_str());
      unbalanced = true;
    }
  if (gate.failed.empty()) return gate;
  // Advice that works for this packing.
  std::string advice = fmt::format("relax it further, or give {} to measure it anyway", option_flag("force"));
  if (unbalanced && !own_springs && held_by_friction(packing))
    advice = fmt::format("it is held by friction: its tangential forces are part of its state, and without them it is "
                         "not a packing at rest; {}, or give {} to measure the fresh-spring state anyway",
                         held_by_friction_advice, option_flag("force"));
  if (!force)
    throw NotAtEquilibrium(fmt::format("{}: not at equilibrium: {}; {}; {}", option_value("in", input), failed, use, advice));
  gate.forced = true;
  return gate;
}

std::vector<std::string> ResponseGate::failed_names() const {
  std::vector<std::string> names;
  for (const auto& c : failed) names.push_back(c.name);
  return names;
}

nlohmann::json response_gate_json(const ResponseGate& gate) {
  nlohmann::json balance = nlohmann::json::object();
  for (const EquilibriumCriterion& c : gate.balance) balance[c.name] = criterion_json(c);
  nlohmann::json j{{"springs", gate.own_springs ? "own" : "fresh"}, {"forced", gate.forced}, {"forced_past", gate.failed_names()}};
  if (gate.own_springs)
    j["own_springs"] = balance;
  else
    j["fresh_springs"] = criterion_json(gate.balance.front());
  return j;
}

JudgedPacking judge_packing(System& packing, const io::RunRecord& record, const std::string& file,
                            const EquilibriumTolerances& tolerances, bool force, const std::string& why) {
  prime_forces(packing);
  JudgedPacking j;
  j.measures = measure_packing(packing);
  j.verdict = recorded_verdict(packing, j.measures, record, file, tolerances);
  j.forced = !j.verdict.at_equilibrium;
  if (j.forced && !force)
    throw NotAtEquilibrium(fmt::format("{}: not at equilibrium ({}); {} ({} runs it anyway)", option_value("in", file),
                                       j.verdict.summary(), why, option_flag("force")));
  return j;
}

nlohmann::json judged_packing_json(const std::string& file, const JudgedPacking& judged) {
  return {{"input", file},
          {"equilibrium", equilibrium_json(judged.verdict)},
          {"forced", judged.forced},
          {"pressure", judged.measures.pressure}};
}

}  // namespace granpack

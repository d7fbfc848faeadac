#include "workflow/packing_gates.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "measure/contacts.h"
#include "measure/measures_json.h"
#include "protocol/relaxation.h"
#include "protocol/strain_step.h"
#include "workflow/option_names.h"

namespace granpack {

const char* const springs_choices =
    "fresh (F_t = 0, alpha k_t: the paper's protocol), own (the packing's own tangential forces and law: a packing held "
    "by friction, docs/linear_response.md \"Frictional packings\") or auto (own where the packing is held by friction, "
    "else fresh)";

void require_springs_name(const std::string& springs) {
  if (springs != "auto" && springs != "fresh" && springs != "own")
    throw InputError(fmt::format("{}: must be auto, fresh or own", option_value("springs", springs)));
}

Springs resolve_springs(const std::string& requested, const System& packing, const std::vector<double>& alphas_given) {
  require_springs_name(requested);
  if (requested == "fresh" || (requested == "auto" && !held_by_friction(packing))) return Springs::fresh;
  const ContactLaw& law = packing.law();
  if (!law.has_tangential())
    throw InputError(fmt::format("{}: the packing's law has no tangential forces: it has no springs of its own "
                                 "(fresh springs measure it at any {})",
                                 option_value("springs", "own"), option("alpha")));
  if (!alphas_given.empty() && (alphas_given.size() != 1 || alphas_given[0] != law.alpha))
    throw InputError(fmt::format("{}: a packing measured with its own springs has its law's alpha, {}; {} measures fresh "
                                 "springs at any alpha",
                                 option_value("alpha", fmt::format("{}", fmt::join(alphas_given, ","))), law.alpha,
                                 option_value("springs", "fresh")));
  return Springs::own;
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

#include "workflow/packing_gates.h"

#include <fmt/format.h>

#include "core/error.h"
#include "dynamics/integrator.h"
#include "measure/measures_json.h"
#include "workflow/option_names.h"

namespace granpack {

ResponseGate check_response_gate(const std::string& input, const EquilibriumVerdict& verdict, double fresh_spring_ratio,
                                 double max_unbalanced, bool force, const std::string& use) {
  ResponseGate gate;
  gate.fresh_springs = {"force_ratio_fresh_springs", fresh_spring_ratio, max_unbalanced, true,
                        fresh_spring_ratio <= max_unbalanced};  // NaN and infinity (no contacts) fail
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
  if (!gate.fresh_springs.ok) fail(gate.fresh_springs, max_unbalanced_option.c_str());
  if (gate.failed.empty()) return gate;
  if (!force)
    throw NotAtEquilibrium(fmt::format("{}: not at equilibrium: {}; {}; relax it further, or give {} to measure it anyway",
                                       option_value("in", input), failed, use, option_flag("force")));
  gate.forced = true;
  return gate;
}

std::vector<std::string> ResponseGate::failed_names() const {
  std::vector<std::string> names;
  for (const auto& c : failed) names.push_back(c.name);
  return names;
}

nlohmann::json response_gate_json(const ResponseGate& gate) {
  return {{"fresh_springs", criterion_json(gate.fresh_springs)}, {"forced", gate.forced}, {"forced_past", gate.failed_names()}};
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

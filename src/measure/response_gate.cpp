#include "measure/response_gate.h"

#include <fmt/format.h>

#include "measure/measures_json.h"
#include "core/error.h"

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
  for (const auto& [name, limit] : {std::pair{"backbone_fraction", "--backbone-floor"},
                                    std::pair{"Z_nonrattler", "the isostatic floor, docs/preparation.md"}})
    if (const EquilibriumCriterion* c = verdict.find(name); c && !c->ok) fail(*c, limit);
  if (!gate.fresh_springs.ok) fail(gate.fresh_springs, "--max-unbalanced");
  if (gate.failed.empty()) return gate;
  if (!force)
    throw NotAtEquilibrium(fmt::format("--in {}: not at equilibrium: {}; {}; relax it further, or give --force (in Python force=True) to measure it anyway",
                                 input, failed, use));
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

}  // namespace granpack

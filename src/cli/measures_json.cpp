#include "cli/measures_json.h"

namespace granpack::cli {

nlohmann::json measures_json(const System& system, const PackingMeasures& m) {
  nlohmann::json stress = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) stress.push_back({m.stress(r, 0), m.stress(r, 1), m.stress(r, 2)});
  const bool plane = system.dim() == 2;
  return {
      {"N", system.size()},
      {"dim", system.dim()},
      {"p", m.pressure},
      {"stress", stress},
      {"phi", m.packing_fraction},
      {"Z", m.coordination.Z},
      {"Z_nonrattler", m.coordination.Z_nonrattler},
      {"rattler_fraction", m.coordination.rattler_fraction},
      {"rattler_rule", m.coordination.rule},
      {"contacts", m.coordination.contacts},
      {"contacts_per_grain_histogram", m.coordination.contacts_per_grain_histogram},
      {"unbalanced_force_ratio", m.unbalanced_force_ratio},
      {"mean_contact_force", m.mean_contact_force},
      {"max_overlap_ratio", m.max_overlap_ratio},
      {"sliding_contacts", m.sliding_contacts},
      {"contact_law", system.law().describe()},
      {"units",
       {{"p", plane ? "N/m (2D: force per length)" : "Pa"},
        {"stress", plane ? "N/m, compressive positive" : "Pa, compressive positive"},
        {"mean_contact_force", "N"}}},
  };
}

}  // namespace granpack::cli

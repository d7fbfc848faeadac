#include "measure/measures_json.h"

#include <cmath>

#include "io/json_values.h"

namespace granpack {

nlohmann::json structure_json(const Structure& s) {
  const bool plane = s.dim == 2;
  return {{"order_parameter", plane ? "psi6" : "q6"},
          {"neighbour_reach", kNeighbourReach},
          {"measured", s.measured},
          {"note", s.note},
          {"grains", s.grains},
          {"mean_neighbours", s.mean_neighbours},
          {"mean_local_order", s.mean_local_order},
          {"global_order", s.global_order},
          {"crystal_like_fraction", s.crystal_like_fraction},
          {"ordered_bond_above", kOrderedBond},
          {"crystal_like_bonds", plane ? kCrystalBonds2D : kCrystalBonds3D},
          {"crystalline_above", kCrystallineFraction}};
}

std::string structure_word(const Structure& s) {
  return !s.measured ? "not measured" : s.crystalline() ? "crystalline" : "amorphous";
}

nlohmann::json measures_json(const System& system, const PackingMeasures& m) {
  const Structure structure = measure_structure(system, m.coordination.is_rattler);
  nlohmann::json stress = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) stress.push_back({m.stress(r, 0), m.stress(r, 1), m.stress(r, 2)});
  const bool plane = system.dim() == 2;
  return {
      {"N", system.size()},
      {"dim", system.dim()},
      {"p", m.pressure},
      {"stress", stress},
      {"phi", m.packing_fraction},
      {"phi_nonrattler", m.packing_fraction_nonrattler},
      {"Z", m.coordination.Z},
      {"Z_nonrattler", m.coordination.Z_nonrattler},
      {"rattler_fraction", m.coordination.rattler_fraction},
      {"rattler_rule", m.coordination.rule},
      {"contacts", m.coordination.contacts},
      {"contacts_per_grain_histogram", m.coordination.contacts_per_grain_histogram},
      {"unbalanced_force_ratio", io::finite_or_null(m.unbalanced_force_ratio)},
      {"torque_ratio", io::finite_or_null(m.torque_ratio)},
      {"mean_contact_force", m.mean_contact_force},
      {"max_overlap_ratio", m.max_overlap_ratio},
      {"sliding_contacts", m.sliding_contacts},
      {"contact_law", system.law().describe()},
      {"structure", structure_word(structure)},
      {"order", structure_json(structure)},
      {"units",
       {{"p", plane ? "N/m (2D: force per length)" : "Pa"},
        {"stress", plane ? "N/m, compressive positive" : "Pa, compressive positive"},
        {"mean_contact_force", "N"}}},
  };
}

nlohmann::json criterion_json(const EquilibriumCriterion& c) {
  return {{"value", io::finite_or_null(c.value)}, {"limit", io::finite_or_null(c.limit)}, {"relation", c.at_most ? "<=" : ">="},
          {"ok", c.ok}};
}

nlohmann::json equilibrium_json(const EquilibriumVerdict& v) {
  nlohmann::json criteria = nlohmann::json::object();
  for (const auto& c : v.criteria) criteria[c.name] = criterion_json(c);
  return {{"verdict", v.at_equilibrium ? "equilibrium" : "not at equilibrium"},
          {"at_equilibrium", v.at_equilibrium},
          {"has_backbone", v.has_backbone},
          {"criteria", criteria},
          {"reasons", v.reasons}};
}

}  // namespace granpack

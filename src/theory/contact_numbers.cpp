#include "theory/contact_numbers.h"

#include <fmt/format.h>

#include <map>

#include "core/error.h"
#include "theory/validate.h"

namespace granpack::theory {

ContactNumberDistribution contact_number_distribution(const std::vector<int>& contacts_per_grain) {
  std::map<int, double> counts;
  double kept = 0.0;
  for (std::size_t a = 0; a < contacts_per_grain.size(); ++a) {
    const int z = contacts_per_grain[a];
    if (z < 0) throw InputError(fmt::format("contacts_per_grain[{}] = {}: must be >= 0", a, z));
    if (z == 0) continue;
    counts[z] += 1.0;
    kept += 1.0;
  }
  if (kept == 0.0) throw InputError("contacts_per_grain: no grain has a contact");
  ContactNumberDistribution out;
  for (const auto& [z, n] : counts) out.push_back({static_cast<double>(z), n / kept});
  return out;
}

ContactNumberDistribution normalised(const ContactNumberDistribution& distribution) {
  double total = 0.0;
  for (std::size_t i = 0; i < distribution.size(); ++i) {
    require_positive(fmt::format("Z[{}]", i), distribution[i].Z, "contacts per grain of class i");
    require_non_negative(fmt::format("c[{}]", i), distribution[i].fraction, "fraction of grains in class i");
    total += distribution[i].fraction;
  }
  if (!(total > 0.0)) throw InputError("contacts-per-grain distribution: empty or all fractions zero");
  ContactNumberDistribution out;
  for (const auto& c : distribution)
    if (c.fraction > 0.0) out.push_back({c.Z, c.fraction / total});
  return out;
}

double mean_contact_number(const ContactNumberDistribution& distribution) {
  double z = 0.0;
  for (const auto& c : distribution) z += c.fraction * c.Z;
  return z;
}

}  // namespace granpack::theory

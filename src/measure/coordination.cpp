#include "measure/coordination.h"

#include <fmt/format.h>

#include <algorithm>

namespace granpack {

Coordination coordination(std::size_t n_grains, int dim, bool frictional, const std::vector<ContactRecord>& contacts) {
  Coordination c;
  c.contacts = contacts.size();
  c.min_contacts = frictional ? 2 : dim + 1;
  c.rule = fmt::format("rattlers: grains with fewer than {} contacts ({}), removed repeatedly with their contacts",
                       c.min_contacts, frictional ? "frictional: 2" : "frictionless: D+1");
  std::vector<int> count(n_grains, 0);
  for (const auto& k : contacts) {
    ++count[k.i];
    ++count[k.j];
  }
  const int max_count = n_grains ? *std::max_element(count.begin(), count.end()) : 0;
  c.contacts_per_grain_histogram.assign(static_cast<std::size_t>(max_count) + 1, 0);
  for (int k : count) ++c.contacts_per_grain_histogram[static_cast<std::size_t>(k)];
  if (n_grains == 0) return c;
  c.Z = 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(n_grains);

  c.is_rattler.assign(n_grains, false);
  std::vector<bool> removed(contacts.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t g = 0; g < n_grains; ++g)
      if (!c.is_rattler[g] && count[g] < c.min_contacts) {
        c.is_rattler[g] = true;
        changed = true;
      }
    for (std::size_t k = 0; k < contacts.size(); ++k)
      if (!removed[k] && (c.is_rattler[contacts[k].i] || c.is_rattler[contacts[k].j])) {
        removed[k] = true;
        --count[contacts[k].i];
        --count[contacts[k].j];
      }
  }
  c.rattlers = static_cast<std::size_t>(std::count(c.is_rattler.begin(), c.is_rattler.end(), true));
  const std::size_t kept_contacts = static_cast<std::size_t>(std::count(removed.begin(), removed.end(), false));
  const std::size_t kept = n_grains - c.rattlers;
  c.rattler_fraction = static_cast<double>(c.rattlers) / static_cast<double>(n_grains);
  c.Z_nonrattler = kept ? 2.0 * static_cast<double>(kept_contacts) / static_cast<double>(kept) : 0.0;
  return c;
}

}  // namespace granpack

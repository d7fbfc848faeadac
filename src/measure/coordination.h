// Coordination number and rattlers (docs/conventions.md
// "Measurements"). Z = 2 N_c / N over all grains;
// Z without rattlers removes, repeatedly, grains with fewer than D + 1
// contacts (frictionless) or fewer than 2 (frictional) together with their
// contacts, until none is left: Z_nr = 2 N_c' / N' over the remaining grains.
// The rule used is reported with the numbers (`rule`).
#pragma once

#include <string>
#include <vector>

#include "measure/contacts.h"

namespace granpack {

struct Coordination {
  double Z = 0.0;
  double Z_nonrattler = 0.0;
  double rattler_fraction = 0.0;
  std::size_t contacts = 0;
  std::size_t rattlers = 0;
  int min_contacts = 0;             // the rattler threshold used
  std::string rule;
  std::vector<bool> is_rattler;     // per grain
  std::vector<std::size_t> contacts_per_grain_histogram;  // [k] = grains with k contacts (all grains)
};

// frictional: whether the grains carry tangential forces (sets the rule).
Coordination coordination(std::size_t n_grains, int dim, bool frictional, const std::vector<ContactRecord>& contacts);

}  // namespace granpack

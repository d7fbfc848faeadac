// Distribution of contacts per grain {Z_i, c_i}: the input of the sc-EMA
// (scema.h). c_i is the fraction of (non-rattler) grains with Z_i contacts,
// which for grains of one size is the volume fraction of the sc-EMA's
// class-i inclusions (paper Sec. IV E).
#pragma once

#include <vector>

namespace granpack::theory {

struct ContactNumberClass {
  double Z = 0.0;         // contacts per grain in this class, > 0
  double fraction = 0.0;  // c_i, > 0; the fractions of a distribution sum to 1
};

using ContactNumberDistribution = std::vector<ContactNumberClass>;

// From the contact count of every grain of a packing (the hook for a state
// file): grains with no contact (rattlers) are left out, as in the paper's
// Z; fractions are relative to the grains kept. Throws InputError if no
// grain has a contact.
ContactNumberDistribution contact_number_distribution(const std::vector<int>& contacts_per_grain);

// Normalises the fractions to sum 1; throws InputError (naming the entry)
// for Z_i <= 0, c_i < 0 or an empty / all-zero distribution. Classes with
// c_i = 0 are dropped.
ContactNumberDistribution normalised(const ContactNumberDistribution& distribution);

// sum_i c_i Z_i of a normalised distribution.
double mean_contact_number(const ContactNumberDistribution& distribution);

}  // namespace granpack::theory

// The zeta-network (Sec. IV H, Eq. (52),
// following Radjai et al.): only the contacts with |F| < zeta, the cut-off,
// take part. For a list of cut-offs this sums, over those contacts, a
// per-contact quantity (e.g. each contact's share of the stress–strain
// tensor, response/contact_moduli.h, whose partial sum gives
// mu(zeta) = Dsigma_12(zeta) / (2 De_12)) and counts
// Z(zeta) = 2 N_c(zeta) / N' over the non-rattler grains (contacts between
// two non-rattlers only), so that Z(zeta -> infinity) is Z without rattlers.
// |F| is the full contact force |f_j| of the record (normal and tangential).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "measure/contacts.h"
#include "measure/coordination.h"

namespace granpack {

struct ZetaPoint {
  double zeta = 0.0;           // cut-off [N]
  double zeta_over_mean = 0.0; // zeta / <|F|>
  std::size_t contacts = 0;    // contacts with |F| < zeta (all)
  double Z = 0.0;              // 2 N_c(zeta) / N' (non-rattlers)
  Eigen::MatrixXd sum;         // sum of the per-contact quantity over the contacts with |F| < zeta
};

struct ZetaNetwork {
  double mean_force = 0.0;  // <|F|> over all contacts [N]
  double max_force = 0.0;   // [N]
  std::vector<ZetaPoint> points;  // in the order of the cut-offs
};

// Cut-offs zeta / <|F|>: `points` values evenly from 0 to max |F| / <|F|>,
// the last raised to the next double so that it includes every contact.
std::vector<double> zeta_cutoffs(const std::vector<ContactRecord>& contacts, std::size_t points);

// `per_contact` holds one matrix (all of the same shape) per record.
ZetaNetwork zeta_network(const std::vector<ContactRecord>& contacts, const std::vector<Eigen::MatrixXd>& per_contact,
                         const Coordination& coordination, const std::vector<double>& cutoffs_over_mean);

}  // namespace granpack

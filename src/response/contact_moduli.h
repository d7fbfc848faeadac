// Each contact's share of the stress–strain tensor B (response/voigt.h
// conventions), from the exact linear response: the change of its term in
// the Love–Weber stress (Eq. (27)) under a unit strain, grains relaxed.
// This is what the zeta-network (Eq. (52), measure/zeta_network.h) sums
// over the contacts with |F| < zeta; summed over all contacts it is B.
//
// Contact c with branch d, reference force f0 = F_n n on j (fresh springs,
// F_t = 0, as in the moduli protocol), under the unit Voigt strain e_I with
// the relaxation q_I of linear_response (generalised displacements u, phi):
//   dd = e d + u_j - u_i,   phi = phi_i + phi_j,
//   df = -(K dd + k_T n x phi)            (stiffness.h, the force change on j)
//   b_c e = -[sym(dd (x) f0) + sym(d (x) df)] / V + sigma_c tr(e),
// tension positive (tau = -sigma), sigma_c = sym(d (x) f0) / V; the last
// term is the volume change of the cell. Summed over the network contacts
// -sym(d (x) df)/V gives C e exactly and -sym(e d (x) f0)/V + sigma tr(e)
// the prestress correction B - C (Wallace), so sum_c b_c = B up to
// sum_g u_g (x) F_g / V: the unbalanced contact forces F_g of the reference
// state (zero at force balance). Contacts outside the network (a rattler)
// do not move with it: df = 0, dd = e d (their prestress term only, as in
// linear_response, whose B counts them in the correction alone).
#pragma once

#include <vector>

#include "measure/contacts.h"
#include "response/linear_response.h"

namespace granpack {

// One Voigt matrix (tension positive) [Pa] (2D: [N/m]) per record, in the
// order of `records`, which must be contact_records(system) of the state
// `response` was computed on (with keep_relaxation; throws InputError
// otherwise or when the response failed).
std::vector<VoigtMatrix> contact_moduli(const System& system, const std::vector<ContactRecord>& records,
                                        const LinearResponse& response);

}  // namespace granpack

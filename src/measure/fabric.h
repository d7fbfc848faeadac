// Fabric tensor of the contact network (isotropy check, docs/analysis.md):
// F = (1/N_c) sum_c n n^T over all contacts (tr F = 1), and its
// anisotropy |F - (1/D) I| / tr F (Frobenius norm of the deviator; D = 2:
// in-plane block). For N_c independent, isotropically distributed normals
// E|dev F|^2 = (1 - 1/D) / N_c, since |n n^T - I/D|^2 = 1 - 1/D per
// contact; `isotropic_within` = 3 sqrt((1 - 1/D) / N_c) is three times
// that rms value: the tolerance an isotropic packing of N_c contacts meets.
#pragma once

#include <vector>

#include "measure/contacts.h"

namespace granpack {

struct Fabric {
  Mat3 tensor = Mat3::Zero();
  double anisotropy = 0.0;        // |dev F| / tr F
  double isotropic_within = 0.0;  // 3 sqrt((1 - 1/D) / N_c)
  bool isotropic() const { return anisotropy <= isotropic_within; }
};

Fabric fabric_tensor(const std::vector<ContactRecord>& contacts, int dim);

}  // namespace granpack

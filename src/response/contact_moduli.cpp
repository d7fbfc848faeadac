#include "response/contact_moduli.h"

#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

namespace {

// Generalised displacement component c (0-2: u, 3-5: phi) of grain g under strain I.
double component(const LinearResponse& r, std::uint32_t g, int c, int I) {
  const int k = r.relaxation_dofs.index[g][static_cast<std::size_t>(c)];
  return k < 0 ? 0.0 : r.relaxation(k, I);
}

Vec3 block(const LinearResponse& r, std::uint32_t g, int first, int I) {
  return {component(r, g, first, I), component(r, g, first + 1, I), component(r, g, first + 2, I)};
}

}  // namespace

std::vector<VoigtMatrix> contact_moduli(const System& system, const std::vector<ContactRecord>& records,
                                        const LinearResponse& response) {
  if (!response.ok()) throw InputError(fmt::format("contact moduli need a successful linear response: {}", response.message));
  if (response.relaxation.cols() == 0 || response.relaxation_dofs.active.size() != system.size())
    throw InputError("contact moduli need the linear response of this state with keep_relaxation");
  const int dim = system.dim();
  const int nv = voigt_size(dim);
  const double V = response.volume;
  const std::vector<ContactStiffness> lin = linearise_contacts(system, records, response.alpha);
  std::vector<VoigtMatrix> out;
  out.reserve(lin.size());
  for (const ContactStiffness& c : lin) {
    const bool network = response.relaxation_dofs.active[c.i] && response.relaxation_dofs.active[c.j];
    const Vec3 f0 = c.normal_force * c.normal;
    const Mat3 sigma_c = symmetric_outer(c.branch, f0) / V;
    const Mat3 K = c.translational();
    VoigtMatrix b(nv, nv);
    for (int I = 0; I < nv; ++I) {
      const Mat3 e = unit_voigt_strain(dim, I);
      Vec3 dd = e * c.branch;
      Vec3 df = Vec3::Zero();
      if (network) {
        dd += block(response, c.j, 0, I) - block(response, c.i, 0, I);
        const Vec3 phi = block(response, c.i, 3, I) + block(response, c.j, 3, I);
        df = -(K * dd + c.k_tangential * c.normal.cross(phi));
      }
      const Mat3 dtau = -(symmetric_outer(dd, f0) + symmetric_outer(c.branch, df)) / V + sigma_c * e.trace();
      for (int J = 0; J < nv; ++J) {
        const auto [a, bb] = voigt_pair(dim, J);
        b(J, I) = dtau(a, bb);
      }
    }
    out.push_back(std::move(b));
  }
  return out;
}

}  // namespace granpack

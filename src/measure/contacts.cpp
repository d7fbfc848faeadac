#include "measure/contacts.h"

#include "contact/pair_kernel.h"

namespace granpack {

std::vector<ContactRecord> contact_records(const System& system) {
  const PairList& pl = system.neighbors().pairs();
  const auto& x = system.particles().position;
  const auto& R = system.particles().radius;
  const auto& history = system.history();
  std::vector<ContactRecord> out;
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p) {
      const std::uint32_t j = pl.partner[p];
      const Vec3 d = x[j] - x[i] + system.cell().image_shift(unpack_image(pl.image[p]));
      const double r = d.norm();
      if (r >= R[i] + R[j]) continue;
      const Vec3 n = d / r;
      Vec3 ft = p < history.size() ? history[p] : Vec3::Zero();  // a copy: the history is untouched
      const PairForce f = contact_force(system.law(), R[i], R[j], n, r, PairMotion{}, ft);
      out.push_back({i, j, d, n, half_overlap(R[i], R[j], r), f.normal_elastic, ft, -f.on_i, f.normal_stiffness,
                     f.tangential_stiffness, f.sliding});
    }
  return out;
}

std::size_t mobilised_contacts(const System& system) {
  if (!system.law().has_tangential()) return 0;
  std::size_t n = 0;
  for (const ContactRecord& c : contact_records(system)) n += is_mobilised(c, system.law().friction) ? 1 : 0;
  return n;
}

bool held_by_friction(const System& packing) {
  if (!packing.law().has_tangential()) return false;
  for (const ContactRecord& c : contact_records(packing))
    if (c.tangential_force.squaredNorm() > 0.0) return true;
  return false;
}

}  // namespace granpack

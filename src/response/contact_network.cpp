#include "response/contact_network.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>

#include "core/error.h"
#include "measure/coordination.h"

namespace granpack {

double network_alpha(const ContactLaw& law, std::optional<double> given, const char* use) {
  const double alpha = given.value_or(law.has_tangential() ? law.alpha : 0.0);
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw InputError(fmt::format("{} alpha = {}: must lie in [0, 1]", use, alpha));
  if (alpha > 0.0 && !(law.k_t > 0.0))
    throw InputError(fmt::format("{} alpha = {} needs the law's k_t > 0 (got {})", use, alpha, law.k_t));
  return alpha;
}

std::size_t ContactNetwork::network_grains() const {
  return static_cast<std::size_t>(std::count(removed.begin(), removed.end(), false));
}

ContactNetwork contact_network(const System& system, double alpha, double antiparallel_tolerance, bool remove_rolling) {
  ContactNetwork net;
  const std::size_t n = system.size();
  net.dim = system.dim();
  net.alpha = alpha;
  net.rotations = alpha > 0.0;
  net.records = contact_records(system);
  net.contacts = linearise_contacts(system, net.records, alpha);
  const Coordination coord = coordination(n, net.dim, net.rotations, net.records);
  net.rattler_rule = coord.rule;
  net.removed = coord.is_rattler;
  net.removed.resize(n, false);
  for (bool r : net.removed) net.rattlers += r ? 1 : 0;

  const int min_contacts = net.rotations ? 2 : net.dim + 1;
  const bool two_contact_modes = net.rotations && net.dim == 3;
  const bool rolling_rule = two_contact_modes && remove_rolling;
  std::vector<int> count(n);
  std::vector<std::array<Vec3, 2>> outward(n);
  for (bool changed = true; changed;) {
    changed = false;
    std::fill(count.begin(), count.end(), 0);
    for (const ContactStiffness& c : net.contacts) {
      if (net.removed[c.i] || net.removed[c.j]) continue;
      for (const auto& [g, nout] : {std::pair{c.i, c.normal}, std::pair{c.j, Vec3(-c.normal)}}) {
        if (count[g] < 2) outward[g][static_cast<std::size_t>(count[g])] = nout;
        ++count[g];
      }
    }
    for (std::size_t g = 0; g < n; ++g) {
      if (net.removed[g]) continue;
      if (count[g] < min_contacts) {
        net.removed[g] = true;
        ++net.rattlers;
        changed = true;
      } else if (rolling_rule && count[g] == 2 && (outward[g][0] + outward[g][1]).norm() > antiparallel_tolerance) {
        net.removed[g] = true;
        ++net.rolling;
        changed = true;
      }
    }
  }
  if (two_contact_modes)
    for (std::size_t g = 0; g < n; ++g) {
      if (net.removed[g] || count[g] != 2) continue;
      const Vec3 axis = (outward[g][0] - outward[g][1]).normalized();
      if ((outward[g][0] + outward[g][1]).norm() <= antiparallel_tolerance)
        net.spin_axes.emplace_back(static_cast<std::uint32_t>(g), axis);
      else
        net.rolling_modes.push_back({static_cast<std::uint32_t>(g), Vec3(-axis.cross(outward[g][0])), axis});
    }
  for (const ContactStiffness& c : net.contacts)
    if (!net.removed[c.i] && !net.removed[c.j]) net.kept.push_back(c);
  return net;
}

}  // namespace granpack

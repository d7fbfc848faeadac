#include "measure/force_chains.h"

#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

ForceChains force_chains(const System& system, const std::vector<ContactRecord>& contacts,
                         const ForceChainSettings& settings) {
  const int dim = system.dim();
  if (settings.axis < 0 || settings.axis >= dim)
    throw InputError(fmt::format("force chains: axis {} is not one of the {} axes of a {}D cell", settings.axis, dim, dim));
  const Cell& cell = system.cell();
  const auto a = static_cast<Eigen::Index>(settings.axis);
  ForceChains out;
  out.axis = settings.axis;
  out.layer_thickness = settings.layer_thickness > 0.0
                            ? settings.layer_thickness
                            : 2.0 * system.particles().max_radius() / cell.perpendicular_width(settings.axis);
  if (!(out.layer_thickness < 0.5))
    throw InputError(fmt::format("force chains: layer thickness {} (reduced) must be below 0.5 of the cell", out.layer_thickness));

  // Per grain: its contacts, with the reduced descent towards the partner.
  struct Link {
    std::size_t contact;
    std::uint32_t partner;
    double down;  // -(H^-1 d)_axis, d from this grain to the partner
  };
  const std::size_t n = system.size();
  std::vector<std::vector<Link>> links(n);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const ContactRecord& c = contacts[k];
    const double ds = cell.reduced(c.branch)(a);
    links[c.i].push_back({k, c.j, -ds});
    links[c.j].push_back({k, c.i, ds});
  }
  auto force = [&](std::size_t k) { return contacts[k].force_on_j.norm(); };

  const double h = out.layer_thickness;
  for (std::uint32_t g = 0; g < n; ++g) {
    const double s = cell.reduced(cell.wrap(system.particles().position[g]))(a);
    if (s < 1.0 - h || links[g].empty()) continue;
    ++out.started;
    ForceChain path;
    path.grains.push_back(g);
    double height = s;  // unwrapped reduced coordinate along the axis
    for (std::uint32_t at = g; height >= h;) {
      const Link* best = nullptr;
      for (const Link& l : links[at])
        if (l.down > 0.0 && (!best || force(l.contact) > force(best->contact))) best = &l;
      if (!best) break;
      height -= best->down;
      at = best->partner;
      path.grains.push_back(at);
      path.contacts.push_back(best->contact);
      path.descent.push_back(s - height);
    }
    if (height < h) out.spanning.push_back(std::move(path));
  }
  return out;
}

std::vector<Vec3> chain_positions(const System& system, const std::vector<ContactRecord>& contacts, const ForceChain& chain) {
  std::vector<Vec3> x{system.cell().wrap(system.particles().position[chain.grains.front()])};
  for (std::size_t k = 0; k < chain.contacts.size(); ++k) {
    const ContactRecord& c = contacts[chain.contacts[k]];
    x.push_back(x.back() + (c.i == chain.grains[k] ? c.branch : Vec3(-c.branch)));
  }
  return x;
}

}  // namespace granpack

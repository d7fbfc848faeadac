#include "measure/zeta_network.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.h"

namespace granpack {

namespace {

double mean_force(const std::vector<ContactRecord>& contacts) {
  double sum = 0.0;
  for (const auto& c : contacts) sum += c.force_on_j.norm();
  return contacts.empty() ? 0.0 : sum / static_cast<double>(contacts.size());
}

double max_force(const std::vector<ContactRecord>& contacts) {
  double m = 0.0;
  for (const auto& c : contacts) m = std::max(m, c.force_on_j.norm());
  return m;
}

}  // namespace

std::vector<double> zeta_cutoffs(const std::vector<ContactRecord>& contacts, std::size_t points) {
  if (points < 2) throw InputError(fmt::format("zeta cut-offs: need at least 2 points (got {})", points));
  const double mean = mean_force(contacts);
  if (!(mean > 0.0)) throw InputError("zeta cut-offs: the packing has no loaded contact");
  const double top = max_force(contacts);
  std::vector<double> out(points);
  for (std::size_t k = 0; k < points; ++k) out[k] = top / mean * static_cast<double>(k) / static_cast<double>(points - 1);
  while (out.back() * mean <= top) out.back() = std::nextafter(out.back(), INFINITY);  // |F| < zeta for all
  return out;
}

ZetaNetwork zeta_network(const std::vector<ContactRecord>& contacts, const std::vector<Eigen::MatrixXd>& per_contact,
                         const Coordination& coordination, const std::vector<double>& cutoffs_over_mean) {
  if (per_contact.size() != contacts.size())
    throw InputError(fmt::format("zeta network: {} per-contact values for {} contacts", per_contact.size(), contacts.size()));
  if (!std::is_sorted(cutoffs_over_mean.begin(), cutoffs_over_mean.end()))
    throw InputError("zeta network: the cut-offs must be ascending");
  ZetaNetwork z;
  z.mean_force = mean_force(contacts);
  z.max_force = max_force(contacts);
  const std::size_t n_grains = coordination.is_rattler.size();
  const std::size_t kept = n_grains - coordination.rattlers;
  auto rattler = [&](std::uint32_t g) { return g < n_grains && coordination.is_rattler[g]; };

  std::vector<std::size_t> order(contacts.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return contacts[a].force_on_j.norm() < contacts[b].force_on_j.norm();
  });
  Eigen::MatrixXd sum = per_contact.empty() ? Eigen::MatrixXd() : Eigen::MatrixXd::Zero(per_contact[0].rows(), per_contact[0].cols());
  std::size_t next = 0, backbone = 0;
  for (double c : cutoffs_over_mean) {
    const double zeta = c * z.mean_force;
    for (; next < order.size() && contacts[order[next]].force_on_j.norm() < zeta; ++next) {
      const ContactRecord& k = contacts[order[next]];
      sum += per_contact[order[next]];
      if (!rattler(k.i) && !rattler(k.j)) ++backbone;
    }
    ZetaPoint p;
    p.zeta = zeta;
    p.zeta_over_mean = c;
    p.contacts = next;
    p.Z = kept ? 2.0 * static_cast<double>(backbone) / static_cast<double>(kept) : 0.0;
    p.sum = sum;
    z.points.push_back(std::move(p));
  }
  return z;
}

}  // namespace granpack

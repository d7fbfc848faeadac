#include "measure/structure.h"

#include <gsl/gsl_sf_legendre.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "neighbor/verlet_list.h"

namespace granpack {

namespace {

constexpr int kL = 6;
// Below this the product of two grains' order magnitudes is round-off (a
// square lattice's psi6 is 0 to 1e-17): such a grain has no orientation,
// and none of its bonds is ordered.
constexpr double kNoOrientation = 1e-16;
// q_6m for m = 0..6; the m < 0 half follows from Y_l,-m = (-1)^m Y_lm*. In 2D only [0] is used: psi6.
using OrderVector = std::array<std::complex<double>, kL + 1>;

struct Neighbour {
  std::uint32_t j;
  Vec3 bond;  // x_j - x_i, minimum image
};

// The geometric neighbours of every grain (the header's rule).
std::vector<std::vector<Neighbour>> geometric_neighbours(const System& system) {
  const Particles& p = system.particles();
  Cell cell = system.cell();
  cell.reduce_basis();
  std::vector<Vec3> x(p.size()), reduced(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    x[i] = cell.wrap(p.position[i]);
    reduced[i] = cell.reduced(x[i]);
  }
  // The list reaches R_i + R_j + skin; this skin covers kNeighbourReach (R_i + R_j) for every pair.
  VerletList list(2.0 * (kNeighbourReach - 1.0) * p.max_radius());
  list.build(cell, reduced, p.radius, 1);  // InputError: the cell is narrower than two shells
  const PairList& pl = list.pairs();
  std::vector<std::vector<Neighbour>> out(p.size());
  for (std::uint32_t i = 0; i + 1 < pl.row_begin.size(); ++i)
    for (std::uint32_t k = pl.row_begin[i]; k < pl.row_begin[i + 1]; ++k) {
      const std::uint32_t j = pl.partner[k];
      const Vec3 d = x[j] - x[i] + cell.image_shift(unpack_image(pl.image[k]));
      const double reach = kNeighbourReach * (p.radius[i] + p.radius[j]);
      if (d.squaredNorm() >= reach * reach) continue;
      out[i].push_back({j, d});
      out[j].push_back({i, -d});
    }
  return out;
}

// sum over m = -6..6 of a_m b_m*, from the m >= 0 halves.
double full_dot(const OrderVector& a, const OrderVector& b) {
  double s = std::real(a[0] * std::conj(b[0]));
  for (int m = 1; m <= kL; ++m) s += 2.0 * std::real(a[m] * std::conj(b[m]));
  return s;
}

// A grain's order vector, averaged over its bonds.
OrderVector order_vector(const std::vector<Neighbour>& neighbours, int dim) {
  OrderVector q{};
  const double weight = 1.0 / static_cast<double>(neighbours.size());
  for (const Neighbour& nb : neighbours) {
    const Vec3& d = nb.bond;
    const double phi = std::atan2(d.y(), d.x());
    if (dim == 2) {
      q[0] += std::polar(weight, kL * phi);
      continue;
    }
    const double cos_theta = d.z() / d.norm();
    for (int m = 0; m <= kL; ++m) q[m] += std::polar(weight * gsl_sf_legendre_sphPlm(kL, m, cos_theta), m * phi);
  }
  return q;
}

// (sum_m |q_m|^2)^(1/2): |psi6| in 2D.
double magnitude(const OrderVector& q, int dim) { return dim == 2 ? std::abs(q[0]) : std::sqrt(full_dot(q, q)); }

// The rotational invariant: |psi6| in 2D, q6 = (4 pi / 13)^(1/2) |q_6| in 3D.
double invariant(const OrderVector& q, int dim) {
  return dim == 2 ? magnitude(q, dim) : std::sqrt(4.0 * std::numbers::pi / (2 * kL + 1)) * magnitude(q, dim);
}

}  // namespace

Structure measure_structure(const System& system, const std::vector<bool>& is_rattler) {
  Structure s;
  s.dim = system.dim();
  const std::size_t n = system.size();
  s.local_order.assign(n, std::numeric_limits<double>::quiet_NaN());
  s.crystal_like.assign(n, false);
  s.neighbours.assign(n, 0);
  std::vector<std::vector<Neighbour>> neighbours;
  try {
    neighbours = geometric_neighbours(system);
  } catch (const InputError&) {
    s.note = "the cell is narrower than two neighbour shells: no structure measured";
    return s;
  }
  s.measured = true;
  std::vector<OrderVector> q(n);
  std::vector<double> norm(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    s.neighbours[i] = static_cast<int>(neighbours[i].size());
  for (std::size_t i = 0; i < n; ++i)
    if (!neighbours[i].empty()) {
      q[i] = order_vector(neighbours[i], s.dim);
      norm[i] = magnitude(q[i], s.dim);
    }
  const int crystal_bonds = s.dim == 2 ? kCrystalBonds2D : kCrystalBonds3D;
  OrderVector bond_sum{};  // of the global order
  double bonds = 0.0, weights = 0.0, local_sum = 0.0;
  std::size_t crystal = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if ((!is_rattler.empty() && is_rattler[i]) || neighbours[i].empty()) continue;
    ++s.grains;
    s.local_order[i] = invariant(q[i], s.dim);
    local_sum += s.local_order[i];
    // The global order: 2D the grains' mean psi6, 3D the bonds' mean q_6m.
    const double n_i = static_cast<double>(neighbours[i].size());
    const double weight = s.dim == 2 ? 1.0 : n_i;
    for (int m = 0; m <= kL; ++m) bond_sum[m] += weight * q[i][m];
    weights += weight;
    bonds += n_i;
    int ordered = 0;
    for (const Neighbour& nb : neighbours[i]) {
      const double product = norm[i] * norm[nb.j];
      if (product > kNoOrientation && full_dot(q[i], q[nb.j]) / product > kOrderedBond) ++ordered;
    }
    s.crystal_like[i] = ordered >= crystal_bonds;
    crystal += s.crystal_like[i] ? 1 : 0;
  }
  if (s.grains == 0) return s;
  const double grains = static_cast<double>(s.grains);
  s.mean_neighbours = bonds / grains;
  s.mean_local_order = local_sum / grains;
  s.crystal_like_fraction = static_cast<double>(crystal) / grains;
  for (auto& c : bond_sum) c /= weights;
  s.global_order = invariant(bond_sum, s.dim);
  return s;
}

}  // namespace granpack

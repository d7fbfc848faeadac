#include "neighbor/verlet_list.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "core/error.h"

namespace granpack {

namespace {

// Grains binned by reduced coordinate; bins[k] lists grains in index order.
struct Bins {
  std::array<int, 3> count{1, 1, 1};
  std::vector<std::uint32_t> begin;    // size bins + 1
  std::vector<std::uint32_t> members;  // grain indices, grouped by bin
  std::vector<std::array<int, 3>> of;  // bin of each grain

  int flat(int a, int b, int c) const { return (a * count[1] + b) * count[2] + c; }
};

Bins make_bins(const Cell& cell, const std::vector<Vec3>& reduced, double cutoff) {
  Bins bins;
  const std::size_t n = reduced.size();
  // Bins no narrower than the cut-off; no more than about 2N + 27 of them.
  const double per_dim_cap = std::max(2.0, std::floor(std::pow(2.0 * static_cast<double>(n) + 27.0, 1.0 / cell.dim())));
  for (int k = 0; k < cell.dim(); ++k) {
    const double w = cell.perpendicular_width(k);
    const double fit = std::floor(w / cutoff);
    if (fit < 2.0)
      throw InputError(fmt::format(
          "cell too small for the neighbour search: perpendicular width {:.4g} m along cell vector {} is less than two "
          "cut-offs (2 x {:.4g} m); use more grains or a smaller skin",
          w, k, cutoff));
    bins.count[k] = static_cast<int>(std::min(fit, per_dim_cap));
  }
  bins.of.resize(n);
  const int total = bins.count[0] * bins.count[1] * bins.count[2];
  bins.begin.assign(static_cast<std::size_t>(total) + 1, 0);
  std::vector<int> flat_of(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::array<int, 3> b{0, 0, 0};
    for (int k = 0; k < cell.dim(); ++k) {
      // Reduced positions are wrapped into [0, 1] (Cell::wrap); s = 1 is the
      // far face of the last bin, so the pair images below stay consistent.
      const double s = std::clamp(reduced[i][k], 0.0, 1.0);
      b[k] = std::min(bins.count[k] - 1, static_cast<int>(s * bins.count[k]));
    }
    bins.of[i] = b;
    flat_of[i] = bins.flat(b[0], b[1], b[2]);
    ++bins.begin[static_cast<std::size_t>(flat_of[i]) + 1];
  }
  for (int k = 0; k < total; ++k) bins.begin[k + 1] += bins.begin[k];
  bins.members.resize(n);
  std::vector<std::uint32_t> fill(bins.begin.begin(), bins.begin.end() - 1);
  for (std::size_t i = 0; i < n; ++i) bins.members[fill[flat_of[i]]++] = static_cast<std::uint32_t>(i);
  return bins;
}

constexpr std::size_t kRowBlock = 512;  // rows per work unit; fixed, so output is thread-count independent

}  // namespace

void VerletList::build(const Cell& reference_cell, const std::vector<Vec3>& reduced, const std::vector<double>& radius,
                       int threads) {
  const std::size_t n = reduced.size();
  if (n >= std::numeric_limits<std::uint32_t>::max()) throw InputError("too many grains for 32-bit neighbour indices");
  max_radius_ = radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
  H0_ = reference_cell.matrix();
  s0_ = reduced;
  const double cutoff = 2.0 * max_radius_ + skin_;
  const Bins bins = make_bins(reference_cell, reduced, cutoff);
  const int dim = reference_cell.dim();

  // The distances in Cartesian form: the reference positions and the 27
  // image shifts mapped once, not every candidate pair.
  std::vector<Vec3> x0(n);
  for (std::size_t i = 0; i < n; ++i) x0[i] = H0_ * reduced[i];
  std::array<Vec3, 27> shift;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -1; c <= 1; ++c) shift[pack_image(a, b, c)] = H0_ * Vec3(a, b, c);

  const std::size_t blocks = (n + kRowBlock - 1) / kRowBlock;
  std::vector<std::vector<std::uint32_t>> block_partner(blocks);
  std::vector<std::vector<std::uint8_t>> block_image(blocks);
  std::vector<std::uint32_t> row_count(n, 0);

#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    auto& partner = block_partner[blk];
    auto& image = block_image[blk];
    const std::size_t end = std::min(n, (blk + 1) * kRowBlock);
    for (std::size_t i = blk * kRowBlock; i < end; ++i) {
      const auto& b = bins.of[i];
      const int zr = dim == 3 ? 1 : 0;
      for (int o0 = -1; o0 <= 1; ++o0)
        for (int o1 = -1; o1 <= 1; ++o1)
          for (int o2 = -zr; o2 <= zr; ++o2) {
            const std::array<int, 3> o{o0, o1, o2};
            std::array<int, 3> c{}, img{0, 0, 0};
            for (int k = 0; k < 3; ++k) {
              c[k] = b[k] + o[k];
              if (c[k] < 0) img[k] = -1;
              if (c[k] >= bins.count[k]) img[k] = 1;
              c[k] -= img[k] * bins.count[k];
            }
            const int cell_index = bins.flat(c[0], c[1], c[2]);
            const std::uint8_t code = pack_image(img[0], img[1], img[2]);
            const Vec3 xi = x0[i] - shift[code];
            for (std::uint32_t m = bins.begin[cell_index]; m < bins.begin[cell_index + 1]; ++m) {
              const std::uint32_t j = bins.members[m];
              if (j <= i) continue;
              const Vec3 d = x0[j] - xi;
              const double reach = radius[i] + radius[j] + skin_;
              if (d.squaredNorm() < reach * reach) {
                partner.push_back(j);
                image.push_back(code);
                ++row_count[i];
              }
            }
          }
    }
  }

  pairs_.row_begin.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) pairs_.row_begin[i + 1] = pairs_.row_begin[i] + row_count[i];
  pairs_.partner.clear();
  pairs_.image.clear();
  pairs_.partner.reserve(pairs_.row_begin[n]);
  pairs_.image.reserve(pairs_.row_begin[n]);
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    pairs_.partner.insert(pairs_.partner.end(), block_partner[blk].begin(), block_partner[blk].end());
    pairs_.image.insert(pairs_.image.end(), block_image[blk].begin(), block_image[blk].end());
  }
  pairs_.build_transpose();
}

bool VerletList::needs_rebuild(const Cell& cell, const std::vector<Vec3>& positions, int threads) const {
  if (positions.size() != s0_.size()) return true;
  const Mat3 F = cell.matrix() * H0_.inverse();
  const double e = (F - Mat3::Identity()).norm();
  const Mat3& H = cell.matrix();
  double delta2 = 0.0;
#pragma omp parallel for reduction(max : delta2) schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t i = 0; i < positions.size(); ++i) delta2 = std::max(delta2, (positions[i] - H * s0_[i]).squaredNorm());
  return skin_ * (1.0 - e) - 2.0 * max_radius_ * e - 2.0 * std::sqrt(delta2) <= 0.0;
}

std::vector<std::size_t> VerletList::spatial_order(const Cell& cell, const std::vector<Vec3>& reduced, double cutoff) {
  const Bins bins = make_bins(cell, reduced, cutoff);
  std::vector<std::size_t> order(reduced.size());
  for (std::size_t m = 0; m < bins.members.size(); ++m) order[m] = bins.members[m];
  return order;
}

}  // namespace granpack

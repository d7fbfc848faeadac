// Cell binning in reduced coordinates + Verlet list with a skin
// (ARCHITECTURE.md, layer `neighbor`). The list is built from a reference
// configuration
// (reduced positions s0 in [0,1) and the cell H0 at build time); it stays
// valid while no pair can have come closer than contact. With F = H H0^-1
// and delta the largest non-affine displacement |x - H s0|, a pair outside
// the list had |d0| >= R_i + R_j + skin, so now
//   |d| >= (1 - |F - I|) (R_i + R_j + skin) - 2 delta,
// and the list must be rebuilt once  skin (1 - e) - 2 R_max e - 2 delta <= 0
// with e = |F - I| (Frobenius norm, an upper bound of the spectral norm).
//
// Bins have a reduced width 1/n_k with n_k = floor(w_k / c), w_k the
// perpendicular width and c = 2 R_max + skin, so any pair within c lies in
// neighbouring bins and its image is the wrap of the bin offset. The cell
// must be at least two cut-offs wide so that every pair has one image.
#pragma once

#include <vector>

#include "core/cell.h"
#include "neighbor/pair_list.h"

namespace granpack {

class VerletList {
 public:
  explicit VerletList(double skin = 0.0) : skin_(skin) {}

  double skin() const { return skin_; }
  // Throws InputError when the cell is narrower than two cut-offs. Both
  // run their loops on `threads` OpenMP threads (the caller's choice:
  // dynamics/parallel.h); the list does not depend on the count.
  void build(const Cell& reference_cell, const std::vector<Vec3>& reduced, const std::vector<double>& radius, int threads);
  bool needs_rebuild(const Cell& cell, const std::vector<Vec3>& positions, int threads) const;

  const PairList& pairs() const { return pairs_; }
  const Mat3& reference_matrix() const { return H0_; }
  const std::vector<Vec3>& reference_reduced() const { return s0_; }
  // Permutation that sorts grains by bin (for cache locality), computed
  // from the given reduced positions; stable, so deterministic.
  static std::vector<std::size_t> spatial_order(const Cell& cell, const std::vector<Vec3>& reduced, double cutoff);

 private:
  double skin_;
  double max_radius_ = 0.0;
  Mat3 H0_ = Mat3::Identity();
  std::vector<Vec3> s0_;
  PairList pairs_;
};

}  // namespace granpack

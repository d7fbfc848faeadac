#include "core/cell.h"

#include <cmath>
#include <fmt/format.h>

#include "core/error.h"

namespace granpack {

Cell::Cell(int dim, const Mat3& H) : dim_(dim), H_(H) {
  if (dim != 2 && dim != 3) throw InputError(fmt::format("dim = {}: must be 2 or 3", dim));
  if (!H.allFinite()) throw InputError("cell matrix has non-finite entries");
  if (dim == 2) {
    if (H(0, 2) != 0.0 || H(1, 2) != 0.0 || H(2, 0) != 0.0 || H(2, 1) != 0.0 || H(2, 2) != 1.0)
      throw InputError("2D cell matrix must be block-diagonal with H_zz = 1");
  }
  if (!(volume() > 0.0)) throw InputError(fmt::format("cell matrix has volume {} (must be > 0, right-handed)", volume()));
  update_inverse();
}

Cell Cell::cube(int dim, double side) {
  if (!(side > 0.0) || !std::isfinite(side)) throw InputError(fmt::format("cell side = {}: must be > 0", side));
  Mat3 H = Mat3::Identity() * side;
  if (dim == 2) H(2, 2) = 1.0;
  return Cell(dim, H);
}

double Cell::volume() const {
  if (dim_ == 2) return H_(0, 0) * H_(1, 1) - H_(0, 1) * H_(1, 0);
  return H_.determinant();
}

void Cell::update_inverse() { Hinv_ = H_.inverse(); }

Vec3 Cell::wrap(const Vec3& x) const {
  // Subtract whole cell vectors until the reduced coordinates, as reduced()
  // computes them, lie in [0, 1]. A position already inside is returned
  // unchanged (bit for bit), so wrapping is idempotent.
  Vec3 y = x;
  for (int pass = 0; pass < 3; ++pass) {
    const Vec3 s = reduced(y);
    std::array<int, 3> n{0, 0, 0};
    bool inside = true;
    for (int k = 0; k < dim_; ++k)
      if (!(s[k] >= 0.0 && s[k] <= 1.0)) {
        n[k] = static_cast<int>(std::floor(s[k]));
        inside = false;
      }
    if (inside) return y;
    y -= image_shift(n);
  }
  return y;
}

Vec3 Cell::minimum_image(const Vec3& d) const {
  Vec3 s = reduced(d);
  for (int k = 0; k < dim_; ++k) s[k] -= std::round(s[k]);
  const Vec3 base = cartesian(s);
  Vec3 best = base;
  double best2 = best.squaredNorm();
  const int zr = dim_ == 3 ? 1 : 0;
  for (int a = -1; a <= 1; ++a)
    for (int b = -1; b <= 1; ++b)
      for (int c = -zr; c <= zr; ++c) {
        const Vec3 cand = base + image_shift({a, b, c});
        const double c2 = cand.squaredNorm();
        if (c2 < best2) {
          best2 = c2;
          best = cand;
        }
      }
  return best;
}

double Cell::perpendicular_width(int k) const { return 1.0 / Hinv_.row(k).norm(); }

double Cell::min_perpendicular_width() const {
  double w = perpendicular_width(0);
  for (int k = 1; k < dim_; ++k) w = std::min(w, perpendicular_width(k));
  return w;
}

void Cell::deform(const Mat3& de) {
  Mat3 e = de;
  if (dim_ == 2) {
    e.row(2).setZero();
    e.col(2).setZero();
  }
  H_ = (Mat3::Identity() + e) * H_;
  update_inverse();
}

bool Cell::reduce_basis() {
  bool changed = false;
  for (int pass = 0; pass < 64; ++pass) {
    bool any = false;
    for (int k = 0; k < dim_; ++k)
      for (int l = 0; l < dim_; ++l) {
        if (k == l) continue;
        const double q = H_.col(l).dot(H_.col(k)) / H_.col(k).squaredNorm();
        const double m = std::round(q);
        if (m != 0.0 && std::abs(q) > 0.5 + 1e-12) {
          H_.col(l) -= m * H_.col(k);
          any = true;
        }
      }
    if (!any) break;
    changed = true;
  }
  if (changed) update_inverse();
  return changed;
}

}  // namespace granpack

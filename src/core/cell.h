// Periodic parallelepiped (docs/conventions.md "Cell and strain"). The
// cell matrix H holds the cell
// vectors as columns; reduced coordinates are s = H^-1 x. In 2D mode the
// cell is periodic in x and y only, H is block-diagonal with H_zz = 1 and
// all grains lie in the plane z = 0; "volume" is then the area.
//
// A strain increment de (symmetric, tension positive) maps H -> (I + de) H
// (Eq. (10)); the caller maps positions the same way. Simple shear makes
// the cell triclinic; reduce_basis() keeps the basis short (a lattice-
// preserving integer change of basis) so that the minimum image below, a
// rounding followed by a search over the neighbouring images, stays exact.
#pragma once

#include <array>

#include "core/types.h"

namespace granpack {

class Cell {
 public:
  Cell(int dim, const Mat3& H);
  static Cell cube(int dim, double side);

  int dim() const { return dim_; }
  const Mat3& matrix() const { return H_; }
  const Mat3& inverse() const { return Hinv_; }
  double volume() const;  // [m^3]; [m^2] in 2D

  Vec3 reduced(const Vec3& x) const { return Hinv_ * x; }
  Vec3 cartesian(const Vec3& s) const { return H_ * s; }
  // Position mapped into the primary cell (reduced coordinates in [0, 1]);
  // a position already inside is returned unchanged.
  Vec3 wrap(const Vec3& x) const;
  // Shortest periodic image of the separation d.
  Vec3 minimum_image(const Vec3& d) const;
  // Distance between the two faces spanned by the other cell vectors.
  double perpendicular_width(int k) const;
  double min_perpendicular_width() const;

  // Cartesian offset of the periodic image with integer index n.
  Vec3 image_shift(const std::array<int, 3>& n) const {
    return H_.col(0) * n[0] + H_.col(1) * n[1] + H_.col(2) * n[2];
  }

  // H -> (I + de) H. In 2D the out-of-plane components of de are ignored.
  void deform(const Mat3& de);
  // Shortens the basis (Lagrange–Gauss reduction) without changing the
  // lattice; returns true if the basis changed.
  bool reduce_basis();

 private:
  void update_inverse();

  int dim_;
  Mat3 H_;
  Mat3 Hinv_;
};

}  // namespace granpack

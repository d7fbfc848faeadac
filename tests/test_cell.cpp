// Cell: minimum image in sheared (triclinic) cells against a brute-force
// search over images, the affine map, wrapping and basis reduction.
#include <gtest/gtest.h>

#include "core/cell.h"
#include "core/error.h"
#include "core/random.h"

using namespace granpack;

namespace {

// Brute force: the shortest of all images within +-6 cells (|d| < 2.5 sides plus tilt).
Vec3 brute_minimum_image(const Cell& cell, const Vec3& d) {
  Vec3 best = d;
  const int zr = cell.dim() == 3 ? 6 : 0;
  for (int a = -6; a <= 6; ++a)
    for (int b = -6; b <= 6; ++b)
      for (int c = -zr; c <= zr; ++c) {
        const Vec3 cand = d + cell.image_shift({a, b, c});
        if (cand.squaredNorm() < best.squaredNorm()) best = cand;
      }
  return best;
}

Cell sheared_cell(int dim, double tilt) {
  Mat3 H = Mat3::Identity();
  H(0, 1) = tilt;  // simple shear: the second cell vector leans along x
  if (dim == 3) H(1, 2) = 0.5 * tilt;
  H *= 2.0e-3;
  if (dim == 2) H(2, 2) = 1.0;
  return Cell(dim, H);
}

}  // namespace

TEST(Cell, MinimumImageMatchesBruteForceInShearedCells) {
  Random rng(7);
  for (int dim : {2, 3})
    for (double tilt : {0.0, 0.2, 0.5, -0.5, 1.3}) {
      Cell cell = sheared_cell(dim, tilt);
      cell.reduce_basis();  // large tilts are folded back, as the engine does
      for (int k = 0; k < 500; ++k) {
        Vec3 d(rng.uniform(-5e-3, 5e-3), rng.uniform(-5e-3, 5e-3), dim == 3 ? rng.uniform(-5e-3, 5e-3) : 0.0);
        const Vec3 mine = cell.minimum_image(d);
        const Vec3 ref = brute_minimum_image(cell, d);
        // Same image (ties have measure zero): exact up to the rounding of H n.
        EXPECT_NEAR(mine.norm(), ref.norm(), 1e-15) << "dim " << dim << " tilt " << tilt;
      }
    }
}

TEST(Cell, ReduceBasisKeepsTheLattice) {
  Cell cell = sheared_cell(3, 1.3);
  const Mat3 before = cell.matrix();
  ASSERT_TRUE(cell.reduce_basis());
  // New basis = old basis times an integer unimodular matrix.
  const Mat3 M = before.inverse() * cell.matrix();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(M(i, j), std::round(M(i, j)), 1e-12);
  EXPECT_NEAR(std::abs(M.determinant()), 1.0, 1e-12);
  EXPECT_NEAR(cell.volume(), Cell(3, before).volume(), 1e-20);
}

TEST(Cell, AffineDeformationMapsTheCell) {
  Cell cell = Cell::cube(3, 1e-3);
  Mat3 de = Mat3::Zero();
  de(0, 0) = 1e-3;
  de(0, 1) = de(1, 0) = 2e-4;
  const Vec3 s(0.3, 0.6, 0.9);
  const Vec3 x = cell.cartesian(s);
  cell.deform(de);
  // A point fixed in reduced coordinates moves affinely: x -> (I + de) x.
  const Vec3 expected = (Mat3::Identity() + de) * x;
  EXPECT_LT((cell.cartesian(s) - expected).norm(), 1e-18);
  EXPECT_NEAR(cell.volume(), 1e-9 * (Mat3::Identity() + de).determinant(), 1e-22);
}

TEST(Cell, TwoDimensionalCellIgnoresOutOfPlaneStrain) {
  Cell cell = Cell::cube(2, 1e-3);
  Mat3 de = Mat3::Constant(1e-3);
  cell.deform(de);
  EXPECT_EQ(cell.matrix()(2, 2), 1.0);
  EXPECT_EQ(cell.matrix()(0, 2), 0.0);
  EXPECT_NEAR(cell.volume(), 1e-6 * (1.001 * 1.001 - 1e-6), 1e-18);
}

TEST(Cell, WrapPutsPointsInThePrimaryCell) {
  Cell cell = sheared_cell(3, 0.4);
  Random rng(3);
  for (int k = 0; k < 200; ++k) {
    const Vec3 x(rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2), rng.uniform(-1e-2, 1e-2));
    const Vec3 s = cell.reduced(cell.wrap(x));
    // Exactly inside, as reduced() sees it: the neighbour bins rely on it.
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(s[c], 0.0);
      EXPECT_LE(s[c], 1.0);
    }
    EXPECT_EQ(cell.wrap(cell.wrap(x)), cell.wrap(x)) << "wrapping must be idempotent";
    // Same point modulo the lattice.
    const Vec3 diff = cell.reduced(x - cell.wrap(x));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(diff[c], std::round(diff[c]), 1e-9);
  }
}

TEST(Cell, RejectsBadMatrices) {
  EXPECT_THROW(Cell(4, Mat3::Identity()), InputError);
  EXPECT_THROW(Cell(3, -Mat3::Identity()), InputError);
  Mat3 H = Mat3::Identity();
  H(0, 2) = 0.1;
  EXPECT_THROW(Cell(2, H), InputError);
}

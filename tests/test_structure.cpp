// measure/structure.h against closed forms: the triangular and square
// lattices in 2D (|psi6| = 1 and 0), FCC, HCP and BCC in 3D (q6 of their
// first shells, computed independently with SciPy's sph_harm: FCC
// 0.5745242597140697, HCP 0.48476168522368324, BCC with its 8 + 6
// neighbours inside 1.3 d 0.5106882308569509), every lattice grain
// crystal-like where its order is hexatic or Steinhardt's; and a random
// (Poisson) gas, whose neighbours lie in independent uniform directions so
// that <n |psi6|^2> = <n q6^2> = 1 exactly: measured within 4 standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "measure/structure.h"
#include "test_support.h"

namespace granpack {
namespace {

// A lattice of touching grains of radius R: the conventional cell (columns
// `cell` in units of the nearest-neighbour distance d = 2R), its sites in
// reduced coordinates, repeated `copies` times along each axis.
System lattice(int dim, const Mat3& cell, const std::vector<Vec3>& sites, int copies, double R = 1e-4) {
  const double d = 2.0 * R;
  Particles p;
  const int copies_z = dim == 3 ? copies : 1;
  p.resize(sites.size() * static_cast<std::size_t>(copies * copies * copies_z));
  std::size_t k = 0;
  for (int x = 0; x < copies; ++x)
    for (int y = 0; y < copies; ++y)
      for (int z = 0; z < copies_z; ++z)
        for (const Vec3& s : sites) {
          // off the cell faces by a tenth of a site spacing
          p.position[k] = d * cell * (Vec3(x, y, z) + s + Vec3(0.1, 0.1, dim == 3 ? 0.1 : 0.0));
          if (dim == 2) p.position[k].z() = 0.0;
          p.radius[k] = R;
          p.id[k] = static_cast<Index>(k);
          ++k;
        }
  p.assign_mass(Material{});
  Mat3 H = d * cell * Vec3(copies, copies, copies_z).asDiagonal().toDenseMatrix();
  if (dim == 2) H(2, 2) = 1.0;
  return System(Cell(dim, H), std::move(p), ContactLaw::frictionless(Material{}), 0.1 * R);
}

Mat3 diagonal(double a, double b, double c) { return Vec3(a, b, c).asDiagonal().toDenseMatrix(); }

void expect_lattice(const System& s, double order, double crystal_fraction, const char* what) {
  const Structure st = measure_structure(s, {});
  ASSERT_TRUE(st.measured) << what << ": " << st.note;
  EXPECT_EQ(st.grains, s.size()) << what;
  for (double q : st.local_order) EXPECT_NEAR(q, order, 1e-10) << what;
  EXPECT_NEAR(st.global_order, order, 1e-10) << what << ": every grain alike";
  EXPECT_EQ(st.crystal_like_fraction, crystal_fraction) << what;
}

TEST(Structure, TriangularLatticeIsHexaticAndSquareIsNot) {
  const double h = std::sqrt(3.0);
  System tri = lattice(2, diagonal(1.0, h, 1.0), {{0, 0, 0}, {0.5, 0.5, 0}}, 6);
  expect_lattice(tri, 1.0, 1.0, "triangular");
  EXPECT_EQ(measure_structure(tri, {}).mean_neighbours, 6.0);
  // Square: four neighbours at d (the diagonal ones at 1.41 d lie outside
  // 1.3 d), so psi6 = (1 - 1 + 1 - 1) / 4 = 0, and no bond is ordered.
  System square = lattice(2, diagonal(1.0, 1.0, 1.0), {{0, 0, 0}}, 8);
  expect_lattice(square, 0.0, 0.0, "square");
  EXPECT_EQ(measure_structure(square, {}).mean_neighbours, 4.0);
}

TEST(Structure, FccHcpAndBccHaveTheirQ6) {
  const double s2 = std::sqrt(2.0);
  System fcc = lattice(3, diagonal(s2, s2, s2), {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, 4);
  expect_lattice(fcc, 0.5745242597140697, 1.0, "FCC");
  const double c = std::sqrt(8.0 / 3.0), h = std::sqrt(3.0);
  System hcp = lattice(3, diagonal(1.0, h, c), {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 1.0 / 6.0, 0.5}, {0, 2.0 / 3.0, 0.5}}, 4);
  expect_lattice(hcp, 0.48476168522368324, 1.0, "HCP");
  const double b = 2.0 / std::sqrt(3.0);  // the cubic cell of BCC with nearest neighbours at d
  System bcc = lattice(3, diagonal(b, b, b), {{0, 0, 0}, {0.5, 0.5, 0.5}}, 5);
  expect_lattice(bcc, 0.5106882308569509, 1.0, "BCC");
  EXPECT_EQ(measure_structure(bcc, {}).mean_neighbours, 14.0);
}

TEST(Structure, RattlersGetNoValue) {
  System fcc = lattice(3, diagonal(std::sqrt(2.0), std::sqrt(2.0), std::sqrt(2.0)),
                       {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}}, 4);
  std::vector<bool> rattler(fcc.size(), false);
  rattler[3] = true;
  const Structure st = measure_structure(fcc, rattler);
  EXPECT_TRUE(std::isnan(st.local_order[3]));
  EXPECT_FALSE(st.crystal_like[3]);
  EXPECT_EQ(st.grains, fcc.size() - 1);
  EXPECT_EQ(st.crystal_like_fraction, 1.0);
}

// In a Poisson gas the neighbours of a grain lie in independent uniform
// directions: E[|psi6|^2] = E[q6^2] = 1/n for n of them, so the mean of
// n |psi6|^2 (n q6^2) over the grains is 1. A grain's n |psi6|^2 has
// variance about 1 (13 components in 3D: about 2/13); neighbouring grains
// share bonds, so the bound is 4 standard errors of twice the independent
// estimate.
TEST(Structure, RandomGasOrderFallsAsOneOverTheNeighbourCount) {
  for (int dim : {2, 3}) {
    const System gas = testing::gas_system(dim == 3 ? 4000 : 3000, dim, 0.3, 7, ContactLaw::frictionless(Material{}));
    const Structure st = measure_structure(gas, {});
    ASSERT_TRUE(st.measured);
    double sum = 0.0;
    for (std::size_t i = 0; i < gas.size(); ++i)
      if (!std::isnan(st.local_order[i])) sum += st.neighbours[i] * st.local_order[i] * st.local_order[i];
    const double mean = sum / static_cast<double>(st.grains);
    const double variance = dim == 2 ? 1.0 : 2.0 / 13.0;
    const double bound = 4.0 * 2.0 * std::sqrt(variance / static_cast<double>(st.grains));
    std::printf("dim %d: %zu grains, <n> %.2f, <n order^2> = %.4f (bound %.4f), global %.4f, crystal-like %.4f\n", dim,
                st.grains, st.mean_neighbours, mean, bound, st.global_order, st.crystal_like_fraction);
    EXPECT_NEAR(mean, 1.0, bound) << "dim " << dim;
    // The global order of N independent grains is of order N^(-1/2).
    EXPECT_LT(st.global_order, 4.0 / std::sqrt(static_cast<double>(st.grains))) << "dim " << dim;
    EXPECT_LT(st.crystal_like_fraction, 0.01) << "dim " << dim;
  }
}

}  // namespace
}  // namespace granpack

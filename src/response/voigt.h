// Voigt notation for the elastic tensors of the linear response, the
// prestress correction that turns the energy's second derivative C into the
// stress–strain coefficients B a strain step measures (Wallace;
// docs/linear_response.md "5. C and B"),
// and the moduli read from a tensor (isotropic K and mu, every shear
// direction the dynamic method can apply, the softest shear).
//
// Conventions (docs/linear_response.md §6): strain and stress tension
// positive; Voigt order xx, yy, zz, yz, xz, xy in 3D and xx, yy, xy in 2D;
// engineering shear strain (e_yz = 2 eps_yz), so sigma_I = M_IJ e_J and
// M_IJ = M_ijkl with (ij) = pair(I), (kl) = pair(J). Energy density
// U = (1/2) e.C.e. Units: Pa (2D: N/m).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace granpack {

using VoigtMatrix = Eigen::MatrixXd;  // 6x6 (3D) or 3x3 (2D)

inline int voigt_size(int dim) { return dim == 2 ? 3 : 6; }
// Tensor indices (i, j) of Voigt index I.
std::pair<int, int> voigt_pair(int dim, int I);
// Symmetric strain tensor whose Voigt (engineering) vector is the unit vector I.
Mat3 unit_voigt_strain(int dim, int I);
// Voigt name of index I ("xx", "yz", ...).
std::string voigt_name(int dim, int I);

// The acoustic (Christoffel) tensor of propagation direction n (unit):
// Gamma_ik = M_ijkl n_j n_l; rho v^2 of the plane waves along n are its
// eigenvalues, and u.Gamma.u / rho the squared speed of the wave driven along u.
Mat3 acoustic_tensor(const VoigtMatrix& M, int dim, const Vec3& n);

// B - C for the prestress sigma (Love–Weber, compressive positive, as the
// engine reports it). With tau = -sigma (tension positive):
//   B_ijkl = C_ijkl + sym_ij sym_kl(tau_ik d_jl) - tau_ij d_kl,
// which for sigma = p I is -(p/2)(d_ik d_jl + d_il d_jk) + p d_ij d_kl
// (Wallace): mu_B = mu_C - p/2, K_B = K_C + p (1 - 1/D).
VoigtMatrix prestress_correction(const Mat3& stress, int dim);

struct ShearDirection {
  std::string name;  // "simple xy" (de_xy = de_yx = d) or "pure xx-yy" (de_xx = -de_yy = d)
  double modulus;    // [Pa] (2D: [N/m])
};

struct Moduli {
  double bulk = 0.0;   // K, isotropic (Voigt) average: (1/D^2) sum_ij M_iijj
  double shear = 0.0;  // mu, isotropic (Voigt) average over the deviatoric strains
  // The shear moduli of the dynamic method's tests (Eqs. (31), (32)): simple shear
  // mu = M_66-type diagonal, pure shear mu = (M_11 + M_22 - M_12 - M_21)/4.
  std::vector<ShearDirection> directions;
  // Softest shear: half the smallest eigenvalue of the (symmetrised) tensor
  // on the deviatoric strains, in Mandel form; <= every entry above.
  double min_shear = 0.0;
  // K, a listed direction or the softest shear is negative (flagged, not clipped).
  bool has_negative = false;
};

Moduli moduli_of(const VoigtMatrix& M, int dim);

}  // namespace granpack

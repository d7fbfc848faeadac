// Single-particle relaxation theory (paper Sec. V, Eqs. (53)-(60);
// docs/theory.md).
//
// Each grain a (centre at the origin) sees its neighbours move affinely,
// u^(q) = eps . d^(q), d^(q) the branch vector to neighbour q; the grain
// itself translates by X and rotates by omega until the forces and torques
// on it balance. With the relative displacement at contact q
//   Delta^(q) = u^(q) - X - omega x c^(q),   c^(q) = lever n^(q) (centre -> contact point)
// the contact force is (Eq. (59))
//   F^(q) = K_N n n . Delta + alpha K_T (I - n n) . Delta,
// with the pair stiffnesses with respect to the relative displacement of the
// centres (the paper's K_N = 2 mu_g (R xi)^(1/2)/(1 - nu_g) = (k_n/2)(R xi)^(1/2),
// K_T = 4 mu_g (R xi)^(1/2)/(2 - nu_g) = (k_t/2)(R xi)^(1/2)) [N/m].
// sum_q F = 0 and sum_q c x F = 0 is a 6x6 symmetric positive semidefinite
// system A y = b for y = (X, omega), solved with Eigen (pseudo-inverse via
// the eigen-decomposition where A is singular, e.g. alpha = 0 or few
// contacts); the stored energy is (Eq. (60))
//   W_a = 1/2 [sum_q u.S.u - F_u . X - N_u . omega],  b = (F_u, N_u).
// Energy density U = sum_a W_a / (2V): each contact's spring is counted
// once from each of its two grains, hence the 1/2 (the paper's "sum W_a / V"
// leaves this factor implicit; with it, no relaxation plus isotropic
// contacts gives Eqs. (12) and (14) exactly). Since W is quadratic in eps,
// the 6x6 Voigt stiffness C is assembled (engineering shear strains,
// U = 1/2 v.C.v) and
//   K  = (C11+C22+C33 + 2(C12+C13+C23)) / 9        (pure compression),
//   mu = (C11+C22+C33 - C12-C13-C23 + 3(C44+C55+C66)) / 15  (isotropic average),
//   mu_xy = C66 (the paper's simple shear eps_12).
// Relaxation minimises each W_a, so it can only lower the moduli.
// 2D (centres in a plane, branch vectors with zero z): the in-plane strains
// move the neighbours in the plane, and the in-plane translations and the
// spin about z decouple from the out-of-plane ones (mirror symmetry z -> -z),
// so the in-plane block (11, 22, 12) of the same 6x6 C is the 2D stiffness,
// per unit area with V the cell's area, and
//   K  = (C11 + C22 + 2 C12) / 4            (the 2D bulk modulus lambda + mu),
//   mu = (C11 + C22 - 2 C12 + 4 C66) / 8    (isotropic average in the plane).
// Departure: the paper writes the rotational term and the torque with
// d^(q); we use the lever c^(q) (the contact point), which is what a rotation
// moves. For grains of one size the two give the same W_a (omega rescales).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "core/material.h"
#include "core/types.h"

namespace granpack::theory {

// DontAlign: these cross the library boundary, and granpack_lib may be
// built with -march=native (32-byte Eigen alignment) while its users are
// not; an aligned 6x6 member would give the struct two layouts (ABI break).
using Matrix6 = Eigen::Matrix<double, 6, 6, Eigen::DontAlign>;

struct GrainContact {
  Vec3 branch = Vec3::Zero();  // d^(q): centre of the grain -> centre of neighbour q [m]
  double lever = 0.0;          // |c^(q)|: centre -> contact point [m], R_a - xi
  double k_normal = 0.0;       // K_N [N/m]
  double k_tangential = 0.0;   // K_T [N/m] before the alpha scaling
};

using GrainContacts = std::vector<GrainContact>;

// Hertz-Mindlin contact of a grain of radius R_a with a neighbour of radius
// R_b at half overlap xi > 0 along unit n (from a to b): branch
// (R_a + R_b - 2 xi) n, lever R_a - xi, K_N = (k_n/2)(R xi)^(1/2),
// K_T = (k_t/2)(R xi)^(1/2), R = 2 R_a R_b / (R_a + R_b).
GrainContact hertz_mindlin_contact(const Material& material, const Vec3& n, double radius_a, double radius_b,
                                   double xi);

// Half overlap of the average affine approximation (Walton; Sec. V):
//   xi = R [ (3 pi / 2) (1 - nu_g) p / (phi Z mu_g) ]^(2/3).
double emt_overlap(const Material& material, double pressure, double phi, double Z, double radius);

struct GrainRelaxation {
  Vec3 X = Vec3::Zero();      // relaxed translation [m]
  Vec3 omega = Vec3::Zero();  // relaxed rotation [rad]
  double work_affine = 0.0;   // W_a with X = omega = 0 [J]
  double work = 0.0;          // W_a relaxed, Eq. (60) [J]
  bool singular = false;      // A had a null space (pseudo-inverse used)
};

// Eqs. (53)-(60) for one grain under the strain eps (symmetric, tension > 0).
GrainRelaxation relax_grain(const GrainContacts& contacts, const Mat3& strain, double alpha);

struct SingleParticleModuli {
  double alpha = 0.0;
  double bulk = 0.0, shear = 0.0, shear_xy = 0.0;                      // relaxed [Pa]
  double bulk_affine = 0.0, shear_affine = 0.0, shear_xy_affine = 0.0;  // X = omega = 0 [Pa]
  Matrix6 stiffness = Matrix6::Zero();         // relaxed Voigt C [Pa]
  Matrix6 stiffness_affine = Matrix6::Zero();  // affine Voigt C [Pa]
  std::size_t grains = 0, contacts = 0, singular_grains = 0;
  int dim = 3;
};

// Moduli of a packing of grains (each with its contacts) in volume V [m^3]
// (2D: area [m^2]; moduli in Pa m). In 2D every branch vector must lie in
// the plane (z = 0), else InputError.
SingleParticleModuli single_particle_moduli(const std::vector<GrainContacts>& grains, double volume, double alpha,
                                            int dim = 3);
// The same for each alpha (Fig. 12).
std::vector<SingleParticleModuli> single_particle_moduli(const std::vector<GrainContacts>& grains, double volume,
                                                         const std::vector<double>& alphas, int dim = 3);

// K and mu (isotropic average) of a Voigt stiffness matrix in 3D, or of its
// in-plane block in 2D.
double voigt_bulk(const Matrix6& c, int dim = 3);
double voigt_shear(const Matrix6& c, int dim = 3);

}  // namespace granpack::theory

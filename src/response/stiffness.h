// The linearised contact network (docs/linear_response.md §2–§4): each
// contact's 12x12 stiffness block in the generalised coordinates
// (u_i, phi_i, u_j, phi_j), where u is a grain's displacement and
// phi = R theta its rotation theta scaled by its radius (both in m, so the
// blocks are homogeneous in N/m); the force field of an affine strain; the
// degrees of freedom (rattlers removed, one grain's translation pinned);
// the assembled sparse stiffness matrix H. The generalised force is -H q:
// forces on u, torque / R on phi.
//
// One contact, with d = x_j - x_i, r = |d|, n = d / r, P = I - n n,
// [n]x v = n x v, dd = u_j - u_i + e d (e: affine strain) and
// dphi = phi_i + phi_j, linearised as the pair kernel (contact/pair_kernel.h)
// evaluates it:
//   dF_n n + F_n dn = -M_n dd,      M_n = k_N n n - (F_n / r) P,
//   dF_t = T_d dd + T_phi dphi,      T_d = k_T P - (1/r) n F_t^T, T_phi = k_T [n]x,
// with k_N = -dF_n/dr = (1/2) dF_n/dxi and k_T = alpha k_t (R xi)^(1/2) / 2;
// the term (1/r) n F_t^T is the stored force F_t carried into the new
// tangent plane (rotate_into_tangent_plane), which is what makes the
// blocks of a contact that carries F_t non-symmetric. A contact at its
// Coulomb limit that slides (`sliding`) follows the cap instead: with
// t = F_t / |F_t| and Q = I - t t, T_d -> Q T_d - mu_f k_N t n^T, T_phi -> Q T_phi
// (its loading branch). The generalised forces are
//   on u_i: -F_n n + F_t, on u_j: the opposite, on phi_i and phi_j: n x F_t,
// so their changes are (J = -H)
//   on u_i: (M_n + T_d) dd + T_phi dphi,
//   on phi: (-(1/r) [F_t]x P + [n]x T_d) dd + [n]x T_phi dphi.
// With fresh springs (F_t = 0) the block is the symmetric Hessian of
//   E = 1/2 dd.K.dd + k_T dd.[n]x.dphi + 1/2 k_T |P dphi|^2,
//   K = k_N n n + (k_T - F_n / r) P   (`translational`).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <vector>

#include "dynamics/system.h"
#include "measure/contacts.h"

namespace granpack {

struct ContactStiffness {
  std::uint32_t i = 0, j = 0;    // grains, i < j
  Vec3 branch = Vec3::Zero();    // d = x_j - x_i (minimum image) [m]
  Vec3 normal = Vec3::Zero();    // n = d / |d|
  double normal_force = 0.0;     // F_n >= 0 [N]
  double k_normal = 0.0;         // -dF_n/dr = (1/2) dF_n/dxi [N/m]
  double k_tangential = 0.0;     // alpha k_t (R xi)^(1/2) / 2 [N/m] (0 for alpha = 0)
  Vec3 tangential_force = Vec3::Zero();  // F_t on i: zero with fresh springs, the stored one with the packing's own
  double friction = 0.0;                 // mu_f (used when sliding)
  bool sliding = false;                  // at the Coulomb limit, and answering as a sliding contact
  double geometric() const { return normal_force / branch.norm(); }  // F_n / r [N/m]
  // K: the stiffness for the relative displacement of the centres (fresh springs).
  Mat3 translational() const;
};

// The contacts of the records (fresh springs) with tangential stiffness alpha k_t (R xi)^(1/2) / 2.
std::vector<ContactStiffness> linearise_contacts(const System& system, const std::vector<ContactRecord>& records,
                                                 double alpha);

// The contacts of the records with the packing's own springs: its law's
// k_t and alpha, its stored tangential forces and its mu_f. A contact is
// mobilised (measure/contacts.h is_mobilised); with
// `slide_mobilised` the mobilised ones answer as sliding contacts.
std::vector<ContactStiffness> linearise_own_springs(const System& system, const std::vector<ContactRecord>& records,
                                                    double mobilised_tolerance, bool slide_mobilised);

// DontAlign: these cross the library boundary (see theory/single_particle.h).
using ContactBlock = Eigen::Matrix<double, 12, 12, Eigen::DontAlign>;
using ContactVector = Eigen::Matrix<double, 12, 1, Eigen::DontAlign>;

// H = -dG/dq in (u_i, phi_i, u_j, phi_j) (3 + 3 + 3 + 3), G the generalised
// forces: the Hessian of E (symmetric) with fresh springs.
ContactBlock contact_hessian(const ContactStiffness& c);
// Generalised force of the affine strain e with the grains held (-dE/dq at q = 0 with fresh springs).
ContactVector affine_force(const ContactStiffness& c, const Mat3& strain);
// The change of the force on i, -F_n n + F_t, for the change dd of the
// branch and dphi = phi_i + phi_j (the force on j changes by the opposite).
Vec3 force_change_on_i(const ContactStiffness& c, const Vec3& dd, const Vec3& dphi);

// Which generalised coordinates are free. Per grain the six components
// (u_x, u_y, u_z, phi_x, phi_y, phi_z) map to a dof index, or -1 when the
// component is absent (2D: u_z, phi_x, phi_y; without rotations: phi),
// pinned (the translation of one grain fixes the global translations), or
// the grain is removed (a rattler).
// Which springs a linearisation uses.
enum class Springs {
  fresh,  // F_t = 0 and alpha k_t, mu_f large: the paper's moduli protocol
  own,    // the packing's own tangential forces, k_t, alpha and mu_f (a packing held by friction)
};
const char* to_string(Springs s);

// |M - M^T|_F / |M|_F: 0 for a symmetric matrix (dense or sparse).
template <class Matrix>
double antisymmetry(const Matrix& M) {
  const double norm = M.norm();
  return norm > 0.0 ? Matrix(M - Matrix(M.transpose())).norm() / norm : 0.0;
}

struct DofMap {
  int dim = 3;
  bool rotations = false;
  std::vector<bool> active;                // grain takes part (not removed)
  std::vector<std::array<int, 6>> index;   // per grain
  int count = 0;
  // removed: per grain (empty: none). pin: fix the translation of the first active grain.
  static DofMap build(int dim, bool rotations, std::size_t grains, const std::vector<bool>& removed, bool pin);
};

// H over the contacts whose two grains are active (every entry stored; symmetric with fresh springs).
Eigen::SparseMatrix<double> stiffness_matrix(const std::vector<ContactStiffness>& contacts, const DofMap& dofs);
// Generalised forces of the given affine strains (one column each) on the active grains.
Eigen::MatrixXd affine_forces(const std::vector<ContactStiffness>& contacts, const DofMap& dofs,
                              const std::vector<Mat3>& strains);
// sum over the contacts of (e_a d).K.(e_b d): V times the affine tensor for the strains given.
Eigen::MatrixXd affine_energy_matrix(const std::vector<ContactStiffness>& contacts, const std::vector<Mat3>& strains);

}  // namespace granpack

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
// [n]x v = n x v, and the relative displacement of the contact points
//   Delta = (u_j - u_i) + e d - (phi_i + phi_j) x n
// (e: affine strain; the pair kernel's "translation - rotation x n"):
//   E = 1/2 dd.K.dd + k_T dd.[n]x.(phi_i + phi_j) + 1/2 k_T |P (phi_i + phi_j)|^2,
//   dd = u_j - u_i + e d,   K = k_N n n + (k_T - F_n / r) P,
// with k_N = -dF_n/dr = (1/2) dF_n/dxi and k_T = alpha k_t (R xi)^(1/2) / 2.
// F_t = 0 in the reference state (fresh springs, as in the paper's
// strain steps): the stored
// tangential history is ignored.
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
  double geometric() const { return normal_force / branch.norm(); }  // F_n / r [N/m]
  // K: the stiffness for the relative displacement of the centres.
  Mat3 translational() const;
};

// The contacts of the records (fresh springs) with tangential stiffness alpha k_t (R xi)^(1/2) / 2.
std::vector<ContactStiffness> linearise_contacts(const System& system, const std::vector<ContactRecord>& records,
                                                 double alpha);

// DontAlign: these cross the library boundary (see theory/single_particle.h).
using ContactBlock = Eigen::Matrix<double, 12, 12, Eigen::DontAlign>;
using ContactVector = Eigen::Matrix<double, 12, 1, Eigen::DontAlign>;

// Hessian of E in (u_i, phi_i, u_j, phi_j) (3 + 3 + 3 + 3), symmetric.
ContactBlock contact_hessian(const ContactStiffness& c);
// Generalised force of the affine strain e with the grains held: -dE/dq at q = 0.
ContactVector affine_force(const ContactStiffness& c, const Mat3& strain);

// Which generalised coordinates are free. Per grain the six components
// (u_x, u_y, u_z, phi_x, phi_y, phi_z) map to a dof index, or -1 when the
// component is absent (2D: u_z, phi_x, phi_y; without rotations: phi),
// pinned (the translation of one grain fixes the global translations), or
// the grain is removed (a rattler).
struct DofMap {
  int dim = 3;
  bool rotations = false;
  std::vector<bool> active;                // grain takes part (not removed)
  std::vector<std::array<int, 6>> index;   // per grain
  int count = 0;
  // removed: per grain (empty: none). pin: fix the translation of the first active grain.
  static DofMap build(int dim, bool rotations, std::size_t grains, const std::vector<bool>& removed, bool pin);
};

// H over the contacts whose two grains are active (both triangles stored).
Eigen::SparseMatrix<double> stiffness_matrix(const std::vector<ContactStiffness>& contacts, const DofMap& dofs);
// Generalised forces of the given affine strains (one column each) on the active grains.
Eigen::MatrixXd affine_forces(const std::vector<ContactStiffness>& contacts, const DofMap& dofs,
                              const std::vector<Mat3>& strains);
// sum over the contacts of (e_a d).K.(e_b d): V times the affine tensor for the strains given.
Eigen::MatrixXd affine_energy_matrix(const std::vector<ContactStiffness>& contacts, const std::vector<Mat3>& strains);

}  // namespace granpack

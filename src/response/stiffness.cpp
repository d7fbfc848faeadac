#include "response/stiffness.h"

#include <cmath>

#include "contact/pair_kernel.h"

namespace granpack {

namespace {

Mat3 cross_matrix(const Vec3& n) {  // [n]x v = n x v
  Mat3 m;
  m << 0.0, -n.z(), n.y(), n.z(), 0.0, -n.x(), -n.y(), n.x(), 0.0;
  return m;
}

// The contact's Jacobians (header): the changes of the force on i and of
// n x F_t per dd and per dphi.
struct ContactJacobian {
  Mat3 force_d, force_phi, torque_d, torque_phi;
};

ContactJacobian contact_jacobian(const ContactStiffness& c) {
  const Vec3& n = c.normal;
  const double r = c.branch.norm();
  const Mat3 P = Mat3::Identity() - n * n.transpose();
  const Mat3 nx = cross_matrix(n);
  const Vec3& ft = c.tangential_force;
  Mat3 T_d = c.k_tangential * P - (n * ft.transpose()) / r;
  Mat3 T_phi = c.k_tangential * nx;
  if (c.sliding && ft.squaredNorm() > 0.0) {
    const Vec3 t = ft.normalized();
    const Mat3 Q = Mat3::Identity() - t * t.transpose();
    T_d = Q * T_d - (c.friction * c.k_normal) * (t * n.transpose());
    T_phi = Q * T_phi;
  }
  const Mat3 M_n = c.k_normal * (n * n.transpose()) - c.geometric() * P;
  return {M_n + T_d, T_phi, -cross_matrix(ft) * P / r + nx * T_d, nx * T_phi};
}

}  // namespace

Mat3 ContactStiffness::translational() const {
  const Mat3 nn = normal * normal.transpose();
  return k_normal * nn + (k_tangential - geometric()) * (Mat3::Identity() - nn);
}

std::vector<ContactStiffness> linearise_contacts(const System& system, const std::vector<ContactRecord>& records,
                                                 double alpha) {
  const auto& R = system.particles().radius;
  const double k_t = system.law().k_t;
  std::vector<ContactStiffness> out;
  out.reserve(records.size());
  for (const ContactRecord& k : records) {
    ContactStiffness c;
    c.i = k.i;
    c.j = k.j;
    c.branch = k.branch;
    c.normal = k.normal;
    c.normal_force = k.normal_force;
    c.k_normal = 0.5 * k.normal_stiffness;  // dF_n/dr = -(1/2) dF_n/dxi
    c.k_tangential = alpha > 0.0 ? mindlin_stiffness(alpha * k_t, std::sqrt(reduced_radius(R[k.i], R[k.j]) * k.overlap)) : 0.0;
    out.push_back(c);
  }
  return out;
}

std::vector<ContactStiffness> linearise_own_springs(const System& system, const std::vector<ContactRecord>& records,
                                                    double mobilised_tolerance, bool slide_mobilised) {
  const ContactLaw& law = system.law();
  std::vector<ContactStiffness> out = linearise_contacts(system, records, law.has_tangential() ? law.alpha : 0.0);
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].tangential_force = records[k].tangential_force;
    out[k].friction = law.friction;
    out[k].sliding = slide_mobilised && is_mobilised(records[k], law.friction, mobilised_tolerance);
  }
  return out;
}

const char* to_string(Springs s) { return s == Springs::own ? "own" : "fresh"; }

ContactBlock contact_hessian(const ContactStiffness& c) {
  const ContactJacobian J = contact_jacobian(c);
  ContactBlock H = ContactBlock::Zero();
  // blocks: 0 = u_i, 1 = phi_i, 2 = u_j, 3 = phi_j; dd = u_j - u_i, dphi = phi_i + phi_j; H = -dG/dq.
  const int u_i = 0, p_i = 3, u_j = 6, p_j = 9;
  H.block<3, 3>(u_i, u_i) = J.force_d;
  H.block<3, 3>(u_i, u_j) = -J.force_d;
  H.block<3, 3>(u_j, u_i) = -J.force_d;
  H.block<3, 3>(u_j, u_j) = J.force_d;
  for (int p : {p_i, p_j}) {
    H.block<3, 3>(u_i, p) = -J.force_phi;
    H.block<3, 3>(u_j, p) = J.force_phi;
    H.block<3, 3>(p, u_i) = J.torque_d;
    H.block<3, 3>(p, u_j) = -J.torque_d;
    for (int p2 : {p_i, p_j}) H.block<3, 3>(p, p2) = -J.torque_phi;
  }
  return H;
}

ContactVector affine_force(const ContactStiffness& c, const Mat3& strain) {
  const ContactJacobian J = contact_jacobian(c);
  const Vec3 ed = strain * c.branch;
  const Vec3 f = J.force_d * ed;
  const Vec3 g = J.torque_d * ed;
  ContactVector v;
  for (int a = 0; a < 3; ++a) {  // element-wise: GCC 12 misreads Eigen's AVX-512 comma initialiser here
    v(a) = f(a);
    v(3 + a) = g(a);
    v(6 + a) = -f(a);
    v(9 + a) = g(a);
  }
  return v;
}

Vec3 force_change_on_i(const ContactStiffness& c, const Vec3& dd, const Vec3& dphi) {
  const ContactJacobian J = contact_jacobian(c);
  return J.force_d * dd + J.force_phi * dphi;
}

DofMap DofMap::build(int dim, bool rotations, std::size_t grains, const std::vector<bool>& removed, bool pin) {
  DofMap m;
  m.dim = dim;
  m.rotations = rotations;
  m.active.assign(grains, true);
  m.index.assign(grains, {-1, -1, -1, -1, -1, -1});
  bool pinned = !pin;
  for (std::size_t g = 0; g < grains; ++g) {
    if (!removed.empty() && removed[g]) {
      m.active[g] = false;
      continue;
    }
    for (int c = 0; c < 6; ++c) {
      const bool translation = c < 3;
      if (translation && c >= dim) continue;  // 2D: no u_z
      if (!translation && (!rotations || (dim == 2 && c != 5))) continue;  // 2D: phi_z only
      if (translation && !pinned) continue;
      m.index[g][c] = m.count++;
    }
    pinned = true;
  }
  return m;
}

Eigen::SparseMatrix<double> stiffness_matrix(const std::vector<ContactStiffness>& contacts, const DofMap& dofs) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(contacts.size() * (dofs.rotations ? 144 : 36));
  std::array<int, 12> idx;
  for (const ContactStiffness& c : contacts) {
    if (!dofs.active[c.i] || !dofs.active[c.j]) continue;
    for (int a = 0; a < 6; ++a) {
      idx[a] = dofs.index[c.i][a];
      idx[6 + a] = dofs.index[c.j][a];
    }
    const ContactBlock H = contact_hessian(c);
    for (int a = 0; a < 12; ++a) {
      if (idx[a] < 0) continue;
      for (int b = 0; b < 12; ++b)
        if (idx[b] >= 0 && H(a, b) != 0.0) t.emplace_back(idx[a], idx[b], H(a, b));
    }
  }
  Eigen::SparseMatrix<double> H(dofs.count, dofs.count);
  H.setFromTriplets(t.begin(), t.end());
  return H;
}

Eigen::MatrixXd affine_forces(const std::vector<ContactStiffness>& contacts, const DofMap& dofs,
                              const std::vector<Mat3>& strains) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(dofs.count, static_cast<Eigen::Index>(strains.size()));
  for (const ContactStiffness& c : contacts) {
    if (!dofs.active[c.i] || !dofs.active[c.j]) continue;
    for (std::size_t s = 0; s < strains.size(); ++s) {
      const ContactVector v = affine_force(c, strains[s]);
      for (int a = 0; a < 6; ++a) {
        if (dofs.index[c.i][a] >= 0) F(dofs.index[c.i][a], static_cast<Eigen::Index>(s)) += v(a);
        if (dofs.index[c.j][a] >= 0) F(dofs.index[c.j][a], static_cast<Eigen::Index>(s)) += v(6 + a);
      }
    }
  }
  return F;
}

Eigen::MatrixXd affine_energy_matrix(const std::vector<ContactStiffness>& contacts, const std::vector<Mat3>& strains) {
  const auto n = static_cast<Eigen::Index>(strains.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd ed(3, n);
  for (const ContactStiffness& c : contacts) {
    for (Eigen::Index s = 0; s < n; ++s) {
      const Vec3 v = strains[static_cast<std::size_t>(s)] * c.branch;
      for (int a = 0; a < 3; ++a) ed(a, s) = v(a);  // element-wise: see affine_force
    }
    const Mat3 K = c.translational();
    A += ed.transpose() * K * ed;
  }
  return A;
}

}  // namespace granpack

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

ContactBlock contact_hessian(const ContactStiffness& c) {
  const Mat3 K = c.translational();
  const Mat3 A = c.k_tangential * cross_matrix(c.normal);  // k_T [n]x
  const Mat3 P = c.k_tangential * (Mat3::Identity() - c.normal * c.normal.transpose());
  ContactBlock H = ContactBlock::Zero();
  // blocks: 0 = u_i, 1 = phi_i, 2 = u_j, 3 = phi_j. dd = u_j - u_i, phi = phi_i + phi_j.
  const int u_i = 0, p_i = 3, u_j = 6, p_j = 9;
  H.block<3, 3>(u_i, u_i) = K;
  H.block<3, 3>(u_j, u_j) = K;
  H.block<3, 3>(u_i, u_j) = -K;
  H.block<3, 3>(u_j, u_i) = -K;
  for (int p : {p_i, p_j}) {
    H.block<3, 3>(u_j, p) = A;  // k_T dd.[n]x.phi
    H.block<3, 3>(u_i, p) = -A;
    H.block<3, 3>(p, u_j) = A.transpose();
    H.block<3, 3>(p, u_i) = -A.transpose();
    for (int p2 : {p_i, p_j}) H.block<3, 3>(p, p2) = P;  // 1/2 k_T |P phi|^2 ([n]x^T [n]x = P)
  }
  return H;
}

ContactVector affine_force(const ContactStiffness& c, const Mat3& strain) {
  const Vec3 ed = strain * c.branch;
  const Vec3 f = c.translational() * ed;
  const Vec3 g = c.k_tangential * c.normal.cross(ed);  // -dE/dphi = -k_T [n]x^T e d = k_T n x (e d)
  ContactVector v;
  for (int a = 0; a < 3; ++a) {  // element-wise: GCC 12 misreads Eigen's AVX-512 comma initialiser here
    v(a) = f(a);
    v(3 + a) = g(a);
    v(6 + a) = -f(a);
    v(9 + a) = g(a);
  }
  return v;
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

#include "theory/single_particle.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "theory/validate.h"

namespace granpack::theory {

namespace {

using Matrix36 = Eigen::Matrix<double, 3, 6>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6a = Eigen::Matrix<double, 6, 6>;  // local work matrices (aligned)

Mat3 cross_matrix(const Vec3& c) {
  Mat3 m;
  m << 0.0, -c.z(), c.y(), c.z(), 0.0, -c.x(), -c.y(), c.x(), 0.0;
  return m;
}

// S = K_N n n + alpha K_T (I - n n).
Mat3 contact_stiffness(const GrainContact& q, double alpha) {
  const Vec3 n = q.branch.normalized();
  const Mat3 nn = n * n.transpose();
  return q.k_normal * nn + alpha * q.k_tangential * (Mat3::Identity() - nn);
}

// J y = X + omega x c for y = (X, L omega): the rotation is carried as the
// displacement L omega at the grain's mean lever L, so that both blocks of
// A have the same units and scale (an unscaled A has eigenvalues K and K R^2,
// 1e8 apart for R = 0.1 mm, and loses eight digits in the solve).
Matrix36 grain_jacobian(const GrainContact& q, double scale) {
  Matrix36 j;
  j.leftCols<3>() = Mat3::Identity();
  j.rightCols<3>() = -cross_matrix((q.lever / scale) * q.branch.normalized());
  return j;
}

double mean_lever(const GrainContacts& contacts) {
  double sum = 0.0;
  for (const auto& q : contacts) sum += q.lever;
  return sum > 0.0 ? sum / static_cast<double>(contacts.size()) : 1.0;
}

// u = eps d for the Voigt strain v = (e11, e22, e33, 2e23, 2e13, 2e12).
Matrix36 strain_map(const Vec3& d) {
  Matrix36 m = Matrix36::Zero();
  m(0, 0) = d.x(), m(1, 1) = d.y(), m(2, 2) = d.z();
  m(1, 3) = 0.5 * d.z(), m(2, 3) = 0.5 * d.y();
  m(0, 4) = 0.5 * d.z(), m(2, 4) = 0.5 * d.x();
  m(0, 5) = 0.5 * d.y(), m(1, 5) = 0.5 * d.x();
  return m;
}

void require_contacts(const GrainContacts& contacts) {
  for (std::size_t q = 0; q < contacts.size(); ++q) {
    const auto& c = contacts[q];
    if (!(c.branch.allFinite() && c.branch.norm() > 0.0))
      throw InputError(fmt::format("contact[{}].branch: must be a finite, non-zero vector [m]", q));
    require_non_negative(fmt::format("contact[{}].lever", q), c.lever, "m");
    require_non_negative(fmt::format("contact[{}].k_normal", q), c.k_normal, "N/m");
    require_non_negative(fmt::format("contact[{}].k_tangential", q), c.k_tangential, "N/m");
  }
}

// Moore-Penrose inverse of the symmetric positive semidefinite A.
Matrix6a pseudo_inverse(const Matrix6a& a, bool& singular) {
  const Eigen::SelfAdjointEigenSolver<Matrix6a> eig(a);
  const Vector6 lambda = eig.eigenvalues();
  const double tol = 1e-12 * std::max(lambda.cwiseAbs().maxCoeff(), 0.0);
  Vector6 inv = Vector6::Zero();
  singular = false;
  for (int k = 0; k < 6; ++k) {
    if (lambda(k) > tol)
      inv(k) = 1.0 / lambda(k);
    else
      singular = true;
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

}  // namespace

GrainContact hertz_mindlin_contact(const Material& material, const Vec3& n, double radius_a, double radius_b,
                                   double xi) {
  require_material(material);
  require_positive("radius_a", radius_a, "m");
  require_positive("radius_b", radius_b, "m");
  require_positive("xi", xi, "half overlap, m");
  const double R = 2.0 * radius_a * radius_b / (radius_a + radius_b);
  const double root = std::sqrt(R * xi);
  return {(radius_a + radius_b - 2.0 * xi) * n.normalized(), radius_a - xi, 0.5 * material.k_n() * root,
          0.5 * material.k_t() * root};
}

double emt_overlap(const Material& material, double pressure, double phi, double Z, double radius) {
  require_material(material);
  require_positive("p", pressure, "confining pressure");
  require_open_interval("phi", phi, 0.0, 1.0, "volume fraction");
  require_positive("Z", Z, "mean contacts per grain");
  require_positive("radius", radius, "m");
  return radius * std::pow(1.5 * kPi * (1.0 - material.poisson) * pressure / (phi * Z * material.shear_modulus),
                           2.0 / 3.0);
}

GrainRelaxation relax_grain(const GrainContacts& contacts, const Mat3& strain, double alpha) {
  require_contacts(contacts);
  require_non_negative("alpha", alpha, "tangential stiffness scale");
  if (!strain.allFinite() || (strain - strain.transpose()).norm() > 1e-12 * strain.norm())
    throw InputError("strain: must be a finite symmetric 3x3 tensor");
  Matrix6a a = Matrix6a::Zero();
  Vector6 b = Vector6::Zero();
  GrainRelaxation out;
  const double scale = mean_lever(contacts);
  for (const auto& q : contacts) {
    const Mat3 s = contact_stiffness(q, alpha);
    const Matrix36 j = grain_jacobian(q, scale);
    const Vec3 u = strain * q.branch;  // affine displacement of neighbour q (Eq. (10))
    a += j.transpose() * s * j;
    b += j.transpose() * (s * u);  // (F_u, N_u) of Eqs. (57) and (58)
    out.work_affine += 0.5 * u.dot(s * u);
  }
  const Vector6 y = pseudo_inverse(a, out.singular) * b;
  out.X = y.head<3>();
  out.omega = y.tail<3>() / scale;
  out.work = out.work_affine - 0.5 * b.dot(y);  // Eq. (60)
  return out;
}

double voigt_bulk(const Matrix6& c, int dim) {
  if (dim == 2) return (c(0, 0) + c(1, 1) + 2.0 * c(0, 1)) / 4.0;
  return (c(0, 0) + c(1, 1) + c(2, 2) + 2.0 * (c(0, 1) + c(0, 2) + c(1, 2))) / 9.0;
}

double voigt_shear(const Matrix6& c, int dim) {
  if (dim == 2) return (c(0, 0) + c(1, 1) - 2.0 * c(0, 1) + 4.0 * c(5, 5)) / 8.0;
  return (c(0, 0) + c(1, 1) + c(2, 2) - (c(0, 1) + c(0, 2) + c(1, 2)) + 3.0 * (c(3, 3) + c(4, 4) + c(5, 5))) / 15.0;
}

SingleParticleModuli single_particle_moduli(const std::vector<GrainContacts>& grains, double volume, double alpha,
                                            int dim) {
  if (dim != 2 && dim != 3) throw InputError(fmt::format("dim = {}: must be 2 or 3", dim));
  require_positive("volume", volume, dim == 3 ? "m^3" : "cell area, m^2");
  require_non_negative("alpha", alpha, "tangential stiffness scale");
  SingleParticleModuli out;
  out.alpha = alpha;
  out.dim = dim;
  out.grains = grains.size();
  for (const auto& contacts : grains) {
    require_contacts(contacts);
    if (dim == 2)
      for (std::size_t q = 0; q < contacts.size(); ++q)
        if (std::abs(contacts[q].branch.z()) > 1e-12 * contacts[q].branch.norm())
          throw InputError(fmt::format("contact[{}].branch: z = {} m: must be 0 in 2D", q, contacts[q].branch.z()));
    Matrix6a a = Matrix6a::Zero(), b = Matrix6a::Zero(), g = Matrix6a::Zero();
    const double scale = mean_lever(contacts);
    for (const auto& q : contacts) {
      const Mat3 s = contact_stiffness(q, alpha);
      const Matrix36 j = grain_jacobian(q, scale);
      const Matrix36 d = strain_map(q.branch);
      a += j.transpose() * s * j;
      b += j.transpose() * s * d;
      g += d.transpose() * s * d;
    }
    bool singular = false;
    const Matrix6a relaxed = g - b.transpose() * pseudo_inverse(a, singular) * b;
    out.stiffness_affine += g;
    out.stiffness += relaxed;
    out.contacts += contacts.size();
    if (singular && !contacts.empty()) ++out.singular_grains;
  }
  // Each contact is seen by its two grains: U = sum_a W_a / (2V).
  out.stiffness /= 2.0 * volume;
  out.stiffness_affine /= 2.0 * volume;
  out.stiffness = 0.5 * (out.stiffness + out.stiffness.transpose()).eval();
  out.bulk = voigt_bulk(out.stiffness, dim);
  out.shear = voigt_shear(out.stiffness, dim);
  out.shear_xy = out.stiffness(5, 5);
  out.bulk_affine = voigt_bulk(out.stiffness_affine, dim);
  out.shear_affine = voigt_shear(out.stiffness_affine, dim);
  out.shear_xy_affine = out.stiffness_affine(5, 5);
  return out;
}

std::vector<SingleParticleModuli> single_particle_moduli(const std::vector<GrainContacts>& grains, double volume,
                                                         const std::vector<double>& alphas, int dim) {
  std::vector<SingleParticleModuli> out;
  out.reserve(alphas.size());
  for (double alpha : alphas) out.push_back(single_particle_moduli(grains, volume, alpha, dim));
  return out;
}

}  // namespace granpack::theory

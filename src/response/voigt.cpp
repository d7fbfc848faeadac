#include "response/voigt.h"

#include <cmath>

namespace granpack {

namespace {

constexpr std::pair<int, int> kPairs3[6] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
constexpr std::pair<int, int> kPairs2[3] = {{0, 0}, {1, 1}, {0, 1}};

double delta(int a, int b) { return a == b ? 1.0 : 0.0; }

}  // namespace

std::pair<int, int> voigt_pair(int dim, int I) { return dim == 2 ? kPairs2[I] : kPairs3[I]; }

Mat3 unit_voigt_strain(int dim, int I) {
  const auto [i, j] = voigt_pair(dim, I);
  Mat3 e = Mat3::Zero();
  if (i == j) {
    e(i, i) = 1.0;
  } else {  // engineering shear 2 eps_ij = 1
    e(i, j) = 0.5;
    e(j, i) = 0.5;
  }
  return e;
}

Mat3 acoustic_tensor(const VoigtMatrix& M, int dim, const Vec3& n) {
  const int nv = voigt_size(dim);
  int index[3][3];
  for (int I = 0; I < nv; ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    index[i][j] = index[j][i] = I;
  }
  Mat3 gamma = Mat3::Zero();
  for (int i = 0; i < dim; ++i)
    for (int k = 0; k < dim; ++k)
      for (int j = 0; j < dim; ++j)
        for (int l = 0; l < dim; ++l) gamma(i, k) += M(index[i][j], index[k][l]) * n(j) * n(l);
  return gamma;
}

std::string voigt_name(int dim, int I) {
  static const char* axis = "xyz";
  const auto [i, j] = voigt_pair(dim, I);
  return std::string{axis[i], axis[j]};
}

VoigtMatrix prestress_correction(const Mat3& stress, int dim) {
  const Mat3 tau = -stress;  // tension positive
  const int n = voigt_size(dim);
  VoigtMatrix D(n, n);
  for (int I = 0; I < n; ++I)
    for (int J = 0; J < n; ++J) {
      const auto [i, j] = voigt_pair(dim, I);
      const auto [k, l] = voigt_pair(dim, J);
      const double s = 0.25 * (tau(i, k) * delta(j, l) + tau(i, l) * delta(j, k) + tau(j, k) * delta(i, l) +
                               tau(j, l) * delta(i, k));
      D(I, J) = s - tau(i, j) * delta(k, l);
    }
  return D;
}

Moduli moduli_of(const VoigtMatrix& M, int dim) {
  Moduli m;
  const int D = dim;
  const int n = voigt_size(dim);
  double normal_sum = 0.0;
  for (int I = 0; I < D; ++I)
    for (int J = 0; J < D; ++J) normal_sum += M(I, J);
  m.bulk = normal_sum / (D * D);

  static const char* axis = "xyz";
  // pure shear in each pair of axes, then simple shear in each plane
  double pure_sum = 0.0;
  for (int a = 0; a < D; ++a)
    for (int b = a + 1; b < D; ++b) {
      const double mu = 0.25 * (M(a, a) + M(b, b) - M(a, b) - M(b, a));
      pure_sum += mu;
      m.directions.push_back({std::string("pure ") + axis[a] + axis[a] + "-" + axis[b] + axis[b], mu});
    }
  double simple_sum = 0.0;
  for (int I = D; I < n; ++I) {
    simple_sum += M(I, I);
    m.directions.push_back({"simple " + voigt_name(dim, I), M(I, I)});
  }
  // Isotropic projection. 3D: (C11+C22+C33 - C12-C13-C23 + 3(C44+C55+C66)) / 15,
  // and C11+C22+C33 - C12-C13-C23 = 2 sum_pure (for a non-symmetric M the
  // pure shears average M_ab and M_ba). 2D: the mean of the pure and the simple shear.
  if (dim == 3) {
    m.shear = (2.0 * pure_sum + 3.0 * simple_sum) / 15.0;
  } else {
    m.shear = 0.5 * (pure_sum + simple_sum);
  }

  // Mandel form: shear rows and columns scaled by sqrt 2, symmetrised.
  Eigen::VectorXd w = Eigen::VectorXd::Ones(n);
  for (int I = D; I < n; ++I) w(I) = std::sqrt(2.0);
  Eigen::MatrixXd mandel = w.asDiagonal() * M * w.asDiagonal();
  mandel = 0.5 * (mandel + mandel.transpose()).eval();
  // Orthonormal basis of the deviatoric strains: complement of (1,..,1,0..)/sqrt D.
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd iso = Eigen::VectorXd::Zero(n);
  iso.head(D).setConstant(1.0 / std::sqrt(static_cast<double>(D)));
  P -= iso * iso.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> basis(P);
  const Eigen::MatrixXd Q = basis.eigenvectors().rightCols(n - 1);  // eigenvalue 1: the deviatoric subspace
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dev(Q.transpose() * mandel * Q, Eigen::EigenvaluesOnly);
  m.min_shear = 0.5 * dev.eigenvalues()(0);

  m.has_negative = m.bulk < 0.0 || m.min_shear < 0.0;
  for (const auto& d : m.directions) m.has_negative = m.has_negative || d.modulus < 0.0;
  return m;
}

}  // namespace granpack

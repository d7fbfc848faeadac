// The linear response of a packing held by friction, with its own springs
// (response/linear_response.h, docs/linear_response.md "Frictional
// packings"): the exact tangent of the pair kernel with the stored
// tangential forces, entry by entry against finite differences of the
// kernel and of the engine; with fresh springs, the same B as the energy
// route (C plus the Wallace correction), two independent derivations.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/random.h"
#include "io/state_file.h"
#include "kernel_differences.h"
#include "measure/contacts.h"
#include "protocol/strain_step.h"
#include "response/contact_network.h"
#include "response/linear_response.h"
#include "response/vibrational_modes.h"

using namespace granpack;
using granpack::testing::engine_forces;
using granpack::testing::kernel_forces;

namespace {

const std::string kFrictional = std::string(GRANPACK_TEST_DATA) + "/3d_frictional/packing.h5";
const std::string kFrictional2d = std::string(GRANPACK_TEST_DATA) + "/2d_frictional/packing.h5";
const std::string kFrictionless = std::string(GRANPACK_TEST_DATA) + "/3d_frictionless/packing.h5";

System read_packing(const std::string& path) {
  System s = io::read_state_file(path).system;
  prime_forces(s);
  return s;
}

ContactLaw without_cap(ContactLaw law) {
  law.friction = 1e12;  // nothing slides: the sticking tangent
  return law;
}

// The 12 x 12 generalised-force Jacobian of one contact by central
// differences of the pair kernel, starting from its stored force.
ContactBlock kernel_jacobian(const ContactLaw& law, double Ri, double Rj, const ContactStiffness& c, double h) {
  ContactBlock J;
  for (int k = 0; k < 12; ++k) {
    ContactVector q = ContactVector::Zero();
    q(k) = h;
    J.col(k) = (kernel_forces(law, Ri, Rj, c.branch, q, c.tangential_force) -
                kernel_forces(law, Ri, Rj, c.branch, -q, c.tangential_force)) /
               (2.0 * h);
  }
  return J;
}

}  // namespace

TEST(FrictionalTangent, EqualsTheKernelEntryByEntryOnAFrictionalPacking) {
  // Every contact of the N = 150 frictional reference packing, its stored
  // F_t, the cap lifted (sticking). Central differences with h = 1e-3 of
  // the contact's half overlap: the truncation error is the cubic term,
  // ~(h/xi)^2 = 1e-6 of an entry; round-off ~1e-16 r / h, at most 1e-5 for
  // the smallest overlap here (2.6e-12 m against r = 2e-4 m). Bound: 1e-5 of
  // the block's largest entry, per entry.
  const System s = read_packing(kFrictional);
  const ContactLaw law = without_cap(s.law());
  const auto records = contact_records(s);
  const auto contacts = linearise_own_springs(s, records, kMobilisedTolerance, false);
  const auto& R = s.particles().radius;
  double largest_ft = 0.0;
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    const ContactStiffness& c = contacts[k];
    largest_ft = std::max(largest_ft, c.tangential_force.norm() / c.normal_force);
    const ContactBlock H = contact_hessian(c);
    const ContactBlock fd = -kernel_jacobian(law, R[c.i], R[c.j], c, 1e-3 * records[k].overlap);
    const double scale = H.cwiseAbs().maxCoeff();
    for (int a = 0; a < 12; ++a)
      for (int b = 0; b < 12; ++b)
        ASSERT_NEAR(H(a, b), fd(a, b), 1e-5 * scale) << "contact " << k << " entry (" << a << ", " << b << ")";
  }
  EXPECT_GT(largest_ft, 0.1) << "the packing's tangential forces are part of the test";
}

TEST(FrictionalTangent, TheStoredForceMakesItNonSymmetric) {
  // The antisymmetric part of a contact's block comes from its stored force
  // alone (the terms (1/r) n F_t^T and [F_t]x P / r): of the order of
  // |F_t| / r; without F_t the block is symmetric to round-off.
  const System s = read_packing(kFrictional);
  auto contacts = linearise_own_springs(s, contact_records(s), kMobilisedTolerance, false);
  for (ContactStiffness& c : contacts) {
    const ContactBlock H = contact_hessian(c);
    const double antisymmetric = (H - H.transpose()).cwiseAbs().maxCoeff(), size = H.cwiseAbs().maxCoeff();
    const double expected = c.tangential_force.norm() / c.branch.norm();
    EXPECT_GT(antisymmetric, 0.1 * expected);
    EXPECT_LT(antisymmetric, 10.0 * expected);
    c.tangential_force.setZero();
    const ContactBlock H0 = contact_hessian(c);
    EXPECT_LT((H0 - H0.transpose()).cwiseAbs().maxCoeff(), 1e-12 * size);
  }
}

TEST(FrictionalTangent, SlidingContactsFollowTheCapOnTheirLoadingBranch) {
  // A mobilised contact, pushed along a displacement that loads it further:
  // the cap acts at h and 2h, and the one-sided second-order difference
  // (-3 f(0) + 4 f(h) - f(2h)) / 2h, h = 1e-3 xi, equals the
  // sliding tangent along q; the sticking tangent does not. The error is
  // O(h^2) in the cap's curvature: the increment k_T h ~ 1e-3 F_n turns F_t
  // (~0.3 F_n) by ~3e-3 rad, so ~1e-5 relative (1.4e-5 measured at worst);
  // bound 1e-4.
  const System s = read_packing(kFrictional);
  const auto records = contact_records(s);
  auto contacts = linearise_own_springs(s, records, kMobilisedTolerance, true);
  const auto& R = s.particles().radius;
  Random rng(5);
  int tried = 0;
  for (std::size_t k = 0; k < contacts.size() && tried < 20; ++k) {
    ContactStiffness& c = contacts[k];
    if (!c.sliding) continue;
    const double h = 1e-3 * records[k].overlap;
    // Along the stored force: j's contact point moves with F_t on i (it loads).
    ContactVector q = ContactVector::Zero();
    const Vec3 t = c.tangential_force.normalized();
    for (int a = 0; a < 3; ++a) q(6 + a) = t(a) + 0.3 * rng.uniform(-1, 1);
    q.segment<3>(3) = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 0.3;
    bool slid1 = false, slid2 = false;
    const ContactVector f0 = kernel_forces(s.law(), R[c.i], R[c.j], c.branch, ContactVector::Zero(), c.tangential_force);
    const ContactVector f1 = kernel_forces(s.law(), R[c.i], R[c.j], c.branch, h * q, c.tangential_force, &slid1);
    const ContactVector f2 = kernel_forces(s.law(), R[c.i], R[c.j], c.branch, 2.0 * h * q, c.tangential_force, &slid2);
    if (!slid1 || !slid2) continue;
    ++tried;
    const ContactVector fd = (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h);
    const ContactVector sliding = -(contact_hessian(c) * q);
    EXPECT_LT((fd - sliding).norm(), 1e-4 * sliding.norm()) << "contact " << k;
    c.sliding = false;
    const ContactVector sticking = -(contact_hessian(c) * q);
    EXPECT_GT((fd - sticking).norm(), 1e-2 * sliding.norm()) << "contact " << k << ": the cap made no difference";
  }
  EXPECT_GE(tried, 5) << "too few mobilised contacts loaded to test the sliding tangent";
}

TEST(FrictionalTangent, AssembledMatrixEqualsTheEngineWithItsHistory) {
  // The whole network's H and affine forces against the engine's forces and
  // torques with the stored springs (cap lifted), every grain free, in 3D
  // and 2D: amplitude 1e-2 of the smallest overlap (no contact opens or
  // closes; truncation 1e-4 of the weakest contact's force change, far less
  // of the whole; smaller amplitudes meet round-off, 1e-16 of the positions
  // ~1e-3 m), bound 1e-5 of |H q| (5e-7 measured).
  for (const std::string& path : {kFrictional, kFrictional2d}) {
    System s = read_packing(path);
    s.set_law(without_cap(s.law()));
    prime_forces(s);
    const auto records = contact_records(s);
    const auto contacts = linearise_own_springs(s, records, kMobilisedTolerance, false);
    const int dim = s.dim();
    const DofMap dofs = DofMap::build(dim, true, s.size(), {}, false);
    const Eigen::SparseMatrix<double> H = stiffness_matrix(contacts, dofs);
    double smallest = INFINITY;
    for (const ContactRecord& r : records) smallest = std::min(smallest, r.overlap);
    const double h = 1e-2 * smallest;
    Random rng(8);
    Eigen::VectorXd q(dofs.count);
    for (int k = 0; k < dofs.count; ++k) q(k) = h * rng.uniform(-1, 1);
    const Eigen::VectorXd fd =
        0.5 * (engine_forces(s, dofs, q, Mat3::Zero(), true) - engine_forces(s, dofs, -q, Mat3::Zero(), true));
    const Eigen::VectorXd linear = -(H * q);
    EXPECT_LT((fd - linear).norm(), 1e-5 * linear.norm()) << path;
    const double strain = h / (2.0 * s.particles().max_radius());
    for (int I = 0; I < voigt_size(dim); ++I) {
      const Mat3 e = strain * unit_voigt_strain(dim, I);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dofs.count);
      const Eigen::VectorXd fa = 0.5 * (engine_forces(s, dofs, zero, e, true) - engine_forces(s, dofs, zero, -e, true));
      const Eigen::VectorXd aff = affine_forces(contacts, dofs, {e});
      EXPECT_LT((fa - aff).norm(), 1e-5 * aff.norm()) << path << " strain " << I;
    }
  }
}

TEST(FrictionalResponse, WithFreshSpringsTheStressRouteEqualsTheEnergyRoute) {
  // A frictionless packing given fresh springs (F_t = 0, alpha = 1): B from
  // the stress change (the own-spring route) and B = C + the Wallace
  // correction (the energy route) are two derivations of one tensor; they
  // agree to the solver's round-off (1e-9 of the largest entry).
  const System fresh = moduli_state(read_packing(kFrictionless), 1.0);
  LinearResponseOptions energy, stress;
  energy.alpha = 1.0;
  stress.springs = Springs::own;
  const LinearResponse a = linear_response(fresh, energy), b = linear_response(fresh, stress);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  const double scale = a.B.cwiseAbs().maxCoeff();
  EXPECT_LT((a.B - b.B).cwiseAbs().maxCoeff(), 1e-9 * scale) << "energy\n" << a.B << "\nstress\n" << b.B;
  EXPECT_LT((a.B_affine - b.B_affine).cwiseAbs().maxCoeff(), 1e-9 * scale);
  EXPECT_LT(b.stiffness_antisymmetry, 1e-12);
  EXPECT_EQ(b.mobilised_contacts, 0u);
}

TEST(FrictionalResponse, APackingHeldByFrictionIsMeasuredAsItIs) {
  // The frictional reference packing with its own springs: balanced by its
  // own forces and torques (what prepare reported), a positive definite
  // response with a non-symmetric tangent, and sliding contacts that make
  // it softer, not stiffer.
  const System s = read_packing(kFrictional);
  LinearResponseOptions o;
  o.springs = Springs::own;
  const LinearResponse r = linear_response(s, o);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(r.unbalanced_force_ratio, 1e-4);
  EXPECT_LT(r.torque_ratio, 1e-4);
  EXPECT_GT(r.stiffness_antisymmetry, 1e-4);
  // Grains on two contacts stay as struts (five here); only their roll is pinned.
  EXPECT_GT(r.rolling_regularised, 0u);
  EXPECT_GT(r.B_moduli.bulk, 0.0);
  EXPECT_GT(r.B_moduli.shear, 0.0);
  ASSERT_GT(r.mobilised_contacts, 0u);
  EXPECT_LE(r.B_sliding_moduli.shear, r.B_moduli.shear);
  EXPECT_LE(r.B_sliding_moduli.bulk, r.B_moduli.bulk * (1.0 + 1e-9));
  // The fresh-spring measure of the same packing is of another state (F_t = 0, out of balance).
  LinearResponseOptions fresh;
  const LinearResponse f = linear_response(s, fresh);
  EXPECT_GT(f.unbalanced_force_ratio, 0.1);
}

TEST(FrictionalModes, TheSymmetricPartHasTheSpectrumOfTheTangent) {
  // modes with own springs diagonalise S = (H + H^T)/2 (vibrational_modes.h).
  // The whole non-symmetric D = M^(-1/2) H M^(-1/2) of the same network,
  // by Eigen's general eigensolver, must have the same spectrum: its
  // antisymmetric part moves an eigenvalue only at second order.
  const System s = read_packing(kFrictional2d);
  ModesOptions o;
  o.springs = Springs::own;
  o.method = ModesMethod::dense;
  const VibrationalModes m = vibrational_modes(s, o);
  ASSERT_GT(m.stiffness_antisymmetry, 1e-5);

  const ContactNetwork net = contact_network(s, s.law().alpha, o.antiparallel_tolerance, false);
  std::vector<ContactStiffness> kept;
  for (const ContactStiffness& c : linearise_own_springs(s, net.records, kMobilisedTolerance, false))
    if (!net.removed[c.i] && !net.removed[c.j]) kept.push_back(c);
  const DofMap& dofs = m.dof_map;
  const Particles& p = s.particles();
  Eigen::VectorXd inv_sqrt_mass(dofs.count);
  for (std::size_t g = 0; g < s.size(); ++g)
    for (int c = 0; c < 6; ++c)
      if (const int k = dofs.index[g][c]; k >= 0)
        inv_sqrt_mass(k) = 1.0 / std::sqrt(c < 3 ? p.mass[g] : p.inertia[g] / (p.radius[g] * p.radius[g]));
  const Eigen::MatrixXd D = inv_sqrt_mass.asDiagonal() * Eigen::MatrixXd(stiffness_matrix(kept, dofs)) * inv_sqrt_mass.asDiagonal();
  const Eigen::EigenSolver<Eigen::MatrixXd> general(D, false);
  ASSERT_EQ(general.info(), Eigen::Success);
  std::vector<double> real;
  double largest_imaginary = 0.0;
  for (const auto& z : general.eigenvalues()) {
    real.push_back(z.real());
    largest_imaginary = std::max(largest_imaginary, std::abs(z.imag()));
  }
  std::sort(real.begin(), real.end());
  ASSERT_EQ(static_cast<Eigen::Index>(real.size()), m.eigenvalues.size());
  const double scale = m.eigenvalues.cwiseAbs().maxCoeff();
  double largest_difference = 0.0;
  for (std::size_t k = 0; k < real.size(); ++k)
    largest_difference = std::max(largest_difference, std::abs(real[k] - m.eigenvalues(static_cast<Eigen::Index>(k))));
  // Second order: antisymmetry^2 = 5e-9 of the largest omega^2 here;
  // measured 2.1e-9 apart and no imaginary part; bounds 1e-8.
  EXPECT_LT(largest_difference / scale, 1e-8);
  EXPECT_LT(largest_imaginary / scale, 1e-8);
}

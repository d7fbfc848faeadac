#include "response/linear_response.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "measure/contacts.h"
#include "response/contact_network.h"
#include "response/sparse_cholesky.h"
#include "response/stiffness.h"

namespace granpack {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Moduli nan_moduli(int dim) {
  Moduli m = moduli_of(VoigtMatrix::Zero(voigt_size(dim), voigt_size(dim)), dim);
  m.bulk = m.shear = m.min_shear = kNaN;
  for (auto& d : m.directions) d.modulus = kNaN;
  m.has_negative = false;
  return m;
}

}  // namespace

const char* to_string(ResponseStatus s) {
  switch (s) {
    case ResponseStatus::ok: return "ok";
    case ResponseStatus::no_rigid_network: return "no_rigid_network";
    case ResponseStatus::not_positive_definite: return "not_positive_definite";
    case ResponseStatus::ill_conditioned: return "ill_conditioned";
  }
  return "unknown";
}

LinearResponse linear_response(const System& system, const LinearResponseOptions& options) {
  const auto t_start = Clock::now();
  LinearResponse out;
  const int dim = system.dim();
  const int nv = voigt_size(dim);
  const std::size_t n = system.size();
  const ContactLaw& law = system.law();
  const double alpha = network_alpha(law, options.alpha, "linear response");
  if (!(options.min_pivot_ratio >= 0.0)) throw InputError("linear response min_pivot_ratio must be >= 0");
  out.dim = dim;
  out.alpha = alpha;
  out.rotations = alpha > 0.0;
  out.volume = system.cell().volume();
  out.grains = n;

  const ContactNetwork net = contact_network(system, alpha, options.antiparallel_tolerance);
  const std::vector<ContactRecord>& records = net.records;
  const std::vector<ContactStiffness>& contacts = net.contacts;
  const std::vector<ContactStiffness>& kept = net.kept;
  out.contacts = contacts.size();

  // Prestress (fresh springs: normal forces only) and the ignored history.
  double sum_fn = 0.0;
  for (const ContactRecord& k : records) {
    out.stress += symmetric_outer(k.branch, k.normal_force * k.normal);
    sum_fn += k.normal_force;
    if (k.normal_force > 0.0)
      out.ignored_tangential_ratio = std::max(out.ignored_tangential_ratio, k.tangential_force.norm() / k.normal_force);
  }
  out.stress /= out.volume;
  out.pressure = out.stress.trace() / dim;
  const double mean_fn = records.empty() ? 0.0 : sum_fn / static_cast<double>(records.size());

  std::vector<Mat3> strains;
  for (int I = 0; I < nv; ++I) strains.push_back(unit_voigt_strain(dim, I));
  const VoigtMatrix correction = prestress_correction(out.stress, dim);
  out.C_affine = affine_energy_matrix(contacts, strains) / out.volume;
  out.B_affine = out.C_affine + correction;
  out.C_affine_moduli = moduli_of(out.C_affine, dim);
  out.B_affine_moduli = moduli_of(out.B_affine, dim);

  // Network: rattlers removed.
  out.rattler_rule = net.rattler_rule;
  out.rattlers = net.rattlers;
  out.rolling_removed = net.rolling;
  out.spin_regularised = net.spin_axes.size();
  std::vector<Vec3> net_force(n, Vec3::Zero());
  for (const ContactStiffness& c : contacts) {
    net_force[c.i] -= c.normal_force * c.normal;
    net_force[c.j] += c.normal_force * c.normal;
    if ((net.removed[c.i] || net.removed[c.j]) && mean_fn > 0.0)
      out.removed_force_ratio = std::max(out.removed_force_ratio, c.normal_force / mean_fn);
  }
  out.network_contacts = kept.size();
  double sum_unbalanced = 0.0;
  for (std::size_t g = 0; g < n; ++g)
    if (!net.removed[g]) {
      ++out.network_grains;
      sum_unbalanced += net_force[g].norm();
    }
  if (out.network_grains > 0 && mean_fn > 0.0)
    out.unbalanced_force_ratio = sum_unbalanced / static_cast<double>(out.network_grains) / mean_fn;

  auto fail = [&](ResponseStatus s, std::string message) {
    out.status = s;
    out.message = std::move(message);
    out.C = out.B = VoigtMatrix::Constant(nv, nv, kNaN);
    out.C_moduli = out.B_moduli = nan_moduli(dim);
    out.has_negative_modulus = false;
    return out;
  };
  if (out.network_grains < 2 || kept.empty())
    return fail(ResponseStatus::no_rigid_network,
                fmt::format("no rigid network: {} of {} grains and {} of {} contacts remain after removing rattlers ({})",
                            out.network_grains, n, kept.size(), contacts.size(), net.rattler_rule));

  // Assembly: H with one grain's translation pinned, the free spins pinned,
  // and the affine force fields.
  const DofMap dofs = DofMap::build(dim, out.rotations, n, net.removed, true);
  out.dofs = static_cast<std::size_t>(dofs.count);
  Eigen::SparseMatrix<double> H = stiffness_matrix(kept, dofs);
  if (!net.spin_axes.empty()) {
    std::vector<Eigen::Triplet<double>> t;
    std::vector<double> k_reg(n, 0.0);
    for (const ContactStiffness& c : kept) {
      k_reg[c.i] += 0.5 * c.k_tangential;
      k_reg[c.j] += 0.5 * c.k_tangential;
    }
    for (const auto& [g, m] : net.spin_axes) {
      const Mat3 block = k_reg[g] * m * m.transpose();
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) t.emplace_back(dofs.index[g][3 + a], dofs.index[g][3 + b], block(a, b));
    }
    Eigen::SparseMatrix<double> reg(dofs.count, dofs.count);
    reg.setFromTriplets(t.begin(), t.end());
    H += reg;
  }
  const Eigen::MatrixXd f = affine_forces(kept, dofs, strains);
  const Eigen::MatrixXd A_network = affine_energy_matrix(kept, strains);

  // Jacobi scaling S H S makes the pivot ratio a meaningful test of singularity.
  Eigen::VectorXd s(dofs.count);
  for (int k = 0; k < dofs.count; ++k) {
    const double h = H.coeff(k, k);
    if (!(h > 0.0))
      return fail(ResponseStatus::not_positive_definite,
                  fmt::format("stiffness matrix not positive definite: diagonal entry {} of {} is {:.3g} (a grain whose "
                              "contacts give no stiffness along one of its degrees of freedom)",
                              k, dofs.count, h));
    s(k) = 1.0 / std::sqrt(h);
  }
  const Eigen::SparseMatrix<double> Hs = s.asDiagonal() * H * s.asDiagonal();
  out.seconds_assemble = seconds_since(t_start);

  const auto t_factor = Clock::now();
  SparseCholesky chol;
  const SparseCholesky::Status st = chol.factorize(Hs);
  out.seconds_factorize = seconds_since(t_factor);
  if (st != SparseCholesky::Status::ok) {
    // Round-off leaves zero modes of the unit-diagonal matrix at ~1e-15;
    // genuine pivots are O(1) down to the softest mode of the network.
    const SparseCholesky::Inertia in = SparseCholesky::inertia(Hs, 1e-8);
    std::string inertia = "LDL^T broke down on a zero pivot: singular";
    if (in.valid) {
      out.negative_pivots = in.negative;
      out.zero_pivots = in.zero;
      inertia = fmt::format("LDL^T pivots: {} negative (unstable modes under the prestress), {} near zero (floppy "
                            "modes), {} positive",
                            in.negative, in.zero, in.positive);
    }
    return fail(ResponseStatus::not_positive_definite,
                fmt::format("stiffness matrix ({} dofs, {} grains, {} contacts) is singular or indefinite: Cholesky "
                            "failed at column {}; {}. A floppy network or an unremoved rattler has no static response",
                            dofs.count, out.network_grains, kept.size(), chol.failed_column(), inertia));
  }
  out.pivot_ratio = chol.pivot_ratio();
  out.factor_nonzeros = chol.factor_nonzeros();
  if (out.pivot_ratio < options.min_pivot_ratio)
    return fail(ResponseStatus::ill_conditioned,
                fmt::format("stiffness matrix ({} dofs) is numerically singular: pivot ratio {:.3g} < {:.3g} (a floppy "
                            "mode or an unremoved rattler)",
                            dofs.count, out.pivot_ratio, options.min_pivot_ratio));

  const auto t_solve = Clock::now();
  const Eigen::MatrixXd q = s.asDiagonal() * chol.solve(s.asDiagonal() * f);
  const Eigen::MatrixXd residual = H * q - f;
  for (int I = 0; I < nv; ++I) {
    const double fn = f.col(I).norm();
    if (fn > 0.0) out.relative_residual = std::max(out.relative_residual, residual.col(I).norm() / fn);
  }
  out.C = (A_network - f.transpose() * q) / out.volume;
  out.seconds_solve = seconds_since(t_solve);

  out.B = out.C + correction;
  out.C_moduli = moduli_of(out.C, dim);
  out.B_moduli = moduli_of(out.B, dim);
  out.has_negative_modulus = out.B_moduli.has_negative;
  out.message = "ok";
  if (options.keep_relaxation) {
    out.relaxation = q;
    out.relaxation_dofs = dofs;
  }
  return out;
}

}  // namespace granpack

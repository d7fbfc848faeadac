#include "response/linear_response.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

#include "core/error.h"
#include "measure/contacts.h"
#include "response/contact_network.h"
#include "response/sparse_cholesky.h"
#include "response/sparse_lu.h"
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

// The grain's generalised displacement (u, phi) in the columns `column` of q (zero where it has no dof).
std::pair<Vec3, Vec3> grain_motion(const DofMap& dofs, const Eigen::MatrixXd& q, std::uint32_t g, Eigen::Index column) {
  Vec3 u = Vec3::Zero(), phi = Vec3::Zero();
  for (int c = 0; c < 6; ++c)
    if (const int k = dofs.index[g][c]; k >= 0) (c < 3 ? u(c) : phi(c - 3)) = q(k, column);
  return {u, phi};
}

// B itself (tension positive): -dsigma/de for each unit strain, sigma the
// Love–Weber stress (1/V) sum sym(d (x) f_j), f_j = F_n n - F_t, with the
// grains moved by the relaxation q (no columns: held at the affine
// positions). The volume changes by tr(e) V.
VoigtMatrix stress_strain_tensor(const std::vector<ContactStiffness>& contacts, const DofMap* dofs, const Eigen::MatrixXd& q,
                                 const std::vector<Mat3>& strains, const Mat3& stress, double volume, int dim) {
  const int nv = static_cast<int>(strains.size());
  VoigtMatrix B(nv, nv);
  for (int J = 0; J < nv; ++J) {
    const Mat3& e = strains[static_cast<std::size_t>(J)];
    Mat3 change = -e.trace() * stress * volume;
    for (const ContactStiffness& c : contacts) {
      Vec3 dd = e * c.branch, dphi = Vec3::Zero();
      if (dofs) {
        const auto [u_i, phi_i] = grain_motion(*dofs, q, c.i, J);
        const auto [u_j, phi_j] = grain_motion(*dofs, q, c.j, J);
        dd += u_j - u_i;
        dphi = phi_i + phi_j;
      }
      const Vec3 f_j = c.normal_force * c.normal - c.tangential_force;
      change += symmetric_outer(dd, f_j) - symmetric_outer(c.branch, force_change_on_i(c, dd, dphi));
    }
    for (int I = 0; I < nv; ++I) {
      const auto [a, b] = voigt_pair(dim, I);
      B(I, J) = -change(a, b) / volume;
    }
  }
  return B;
}

}  // namespace


const char* to_string(ResponseStatus s) {
  switch (s) {
    case ResponseStatus::ok: return "ok";
    case ResponseStatus::no_rigid_network: return "no_rigid_network";
    case ResponseStatus::not_positive_definite: return "not_positive_definite";
    case ResponseStatus::ill_conditioned: return "ill_conditioned";
    case ResponseStatus::not_converged: return "not_converged";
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
  const bool own = options.springs == Springs::own;
  if (own && !law.has_tangential())
    throw InputError("linear response with the packing's own springs: its law has no tangential part (use fresh springs)");
  if (own && law.tangential == TangentialLaw::Microslip)
    throw InputError("linear response with the packing's own springs: the microslip law (Appendix A) has no single tangent "
                     "(its stiffness depends on the direction of loading); the strain steps measure it");
  if (own && options.alpha && *options.alpha != law.alpha)
    throw InputError(fmt::format("linear response with the packing's own springs: alpha = {} is the law's ({})", *options.alpha,
                                 law.alpha));
  const double alpha = network_alpha(law, options.alpha, "linear response");
  if (!(options.min_pivot_ratio >= 0.0)) throw InputError("linear response min_pivot_ratio must be >= 0");
  out.dim = dim;
  out.alpha = alpha;
  out.rotations = alpha > 0.0;
  out.springs = options.springs;
  out.volume = system.cell().volume();
  out.grains = n;

  // Own springs keep the grains on two contacts (struts held by friction).
  const ContactNetwork net = contact_network(system, alpha, options.antiparallel_tolerance, !own);
  const std::vector<ContactRecord>& records = net.records;
  // Own springs: every contact again with its stored force (sticking), and the network's.
  const std::vector<ContactStiffness> own_contacts =
      own ? linearise_own_springs(system, records, options.mobilised_tolerance, false) : std::vector<ContactStiffness>{};
  const std::vector<ContactStiffness>& contacts = own ? own_contacts : net.contacts;
  std::vector<ContactStiffness> own_kept;
  for (const ContactStiffness& c : own_contacts)
    if (!net.removed[c.i] && !net.removed[c.j]) own_kept.push_back(c);
  const std::vector<ContactStiffness>& kept = own ? own_kept : net.kept;
  out.contacts = contacts.size();

  // Prestress (fresh springs: normal forces only) and the ignored history.
  double sum_fn = 0.0;
  for (const ContactRecord& k : records) {
    out.stress += symmetric_outer(k.branch, own ? k.force_on_j : Vec3(k.normal_force * k.normal));
    sum_fn += k.normal_force;
    if (k.normal_force > 0.0 && !own)
      out.ignored_tangential_ratio = std::max(out.ignored_tangential_ratio, k.tangential_force.norm() / k.normal_force);
    if (own && !net.removed[k.i] && !net.removed[k.j] && is_mobilised(k, law.friction, options.mobilised_tolerance))
      ++out.mobilised_contacts;
  }
  out.stress /= out.volume;
  out.pressure = out.stress.trace() / dim;
  const double mean_fn = records.empty() ? 0.0 : sum_fn / static_cast<double>(records.size());

  std::vector<Mat3> strains;
  for (int I = 0; I < nv; ++I) strains.push_back(unit_voigt_strain(dim, I));
  const VoigtMatrix correction = prestress_correction(out.stress, dim);
  if (own) {  // no energy: B directly
    out.C_affine = VoigtMatrix::Constant(nv, nv, kNaN);
    out.B_affine = stress_strain_tensor(contacts, nullptr, {}, strains, out.stress, out.volume, dim);
  } else {
    out.C_affine = affine_energy_matrix(contacts, strains) / out.volume;
    out.B_affine = out.C_affine + correction;
  }
  out.C_affine_moduli = moduli_of(out.C_affine, dim);
  out.B_affine_moduli = moduli_of(out.B_affine, dim);

  // Network: rattlers removed.
  out.rattler_rule = net.rattler_rule;
  out.rattlers = net.rattlers;
  out.rolling_removed = net.rolling;
  out.spin_regularised = net.spin_axes.size();
  out.rolling_regularised = net.rolling_modes.size();
  std::vector<Vec3> net_force(n, Vec3::Zero()), net_torque(n, Vec3::Zero());  // torque / R
  for (const ContactStiffness& c : contacts) {
    const Vec3 on_i = -c.normal_force * c.normal + c.tangential_force;
    net_force[c.i] += on_i;
    net_force[c.j] -= on_i;
    net_torque[c.i] += c.normal.cross(c.tangential_force);
    net_torque[c.j] += c.normal.cross(c.tangential_force);
    if ((net.removed[c.i] || net.removed[c.j]) && mean_fn > 0.0)
      out.removed_force_ratio = std::max(out.removed_force_ratio, c.normal_force / mean_fn);
  }
  out.network_contacts = kept.size();
  double sum_unbalanced = 0.0, sum_torque = 0.0;
  for (std::size_t g = 0; g < n; ++g)
    if (!net.removed[g]) {
      ++out.network_grains;
      sum_unbalanced += net_force[g].norm();
      sum_torque += net_torque[g].norm();
    }
  if (out.network_grains > 0 && mean_fn > 0.0) {
    out.unbalanced_force_ratio = sum_unbalanced / static_cast<double>(out.network_grains) / mean_fn;
    out.torque_ratio = sum_torque / static_cast<double>(out.network_grains) / mean_fn;
  }

  auto fail = [&](ResponseStatus s, std::string message) {
    out.status = s;
    out.message = std::move(message);
    out.C = out.B = VoigtMatrix::Constant(nv, nv, kNaN);
    out.C_moduli = out.B_moduli = nan_moduli(dim);
    out.B_sliding = VoigtMatrix();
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
  const auto assemble = [&](const std::vector<ContactStiffness>& network) {
    Eigen::SparseMatrix<double> H = stiffness_matrix(network, dofs);
    if (net.spin_axes.empty() && net.rolling_modes.empty()) return H;
    // A stiffness k_reg m m^T along each free motion m of a grain (its
    // contacts' mean k_t): no contact force changes along m, so the strain
    // response is unchanged and H is no longer singular.
    std::vector<Eigen::Triplet<double>> t;
    std::vector<double> k_reg(n, 0.0);
    for (const ContactStiffness& c : network) {
      k_reg[c.i] += 0.5 * c.k_tangential;
      k_reg[c.j] += 0.5 * c.k_tangential;
    }
    const auto pin_motion = [&](std::uint32_t g, const Eigen::Matrix<double, 6, 1>& m) {
      const Eigen::Matrix<double, 6, 6> block = k_reg[g] * m * m.transpose() / m.squaredNorm();
      const int first = m.head<3>().isZero() ? 3 : 0;  // a spin: the rotation block only
      for (int a = first; a < 6; ++a)
        for (int b = first; b < 6; ++b)
          if (dofs.index[g][a] >= 0 && dofs.index[g][b] >= 0) t.emplace_back(dofs.index[g][a], dofs.index[g][b], block(a, b));
    };
    for (const auto& [g, axis] : net.spin_axes) pin_motion(g, (Eigen::Matrix<double, 6, 1>() << Vec3::Zero(), axis).finished());
    for (const ContactNetwork::RollingMode& r : net.rolling_modes)
      pin_motion(r.grain, (Eigen::Matrix<double, 6, 1>() << r.translation, r.rotation).finished());
    Eigen::SparseMatrix<double> reg(dofs.count, dofs.count);
    reg.setFromTriplets(t.begin(), t.end());
    return Eigen::SparseMatrix<double>(H + reg);
  };
  const Eigen::SparseMatrix<double> H = assemble(kept);
  const Eigen::MatrixXd f = affine_forces(kept, dofs, strains);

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
  out.seconds_assemble = seconds_since(t_start);
  const auto residual_of = [&](const Eigen::SparseMatrix<double>& M, const Eigen::MatrixXd& q) {
    const Eigen::MatrixXd residual = M * q - f;
    double worst = 0.0;
    for (int I = 0; I < nv; ++I)
      if (const double fn = f.col(I).norm(); fn > 0.0) worst = std::max(worst, residual.col(I).norm() / fn);
    return worst;
  };

  if (own) {
    // The exact tangent is not symmetric: LU, and B from the stress change.
    out.solver = "lu";
    out.stiffness_antisymmetry = antisymmetry(H);
    const auto solve_lu = [&](const Eigen::SparseMatrix<double>& M, std::optional<Eigen::MatrixXd>& q) -> std::string {
      SparseLU lu;
      const auto t_factor = Clock::now();
      const SparseLU::Status st = lu.factorize(Eigen::SparseMatrix<double>(s.asDiagonal() * M * s.asDiagonal()));
      out.seconds_factorize += seconds_since(t_factor);
      if (st != SparseLU::Status::ok || lu.pivot_ratio() < options.min_pivot_ratio)
        return fmt::format("tangent stiffness matrix ({} dofs, {} grains, {} contacts) is singular: LU pivot ratio {:.3g} "
                           "(a floppy network or an unremoved rattler has no static response)",
                           dofs.count, out.network_grains, kept.size(), lu.pivot_ratio());
      out.pivot_ratio = out.pivot_ratio > 0.0 ? std::min(out.pivot_ratio, lu.pivot_ratio()) : lu.pivot_ratio();
      out.factor_nonzeros = lu.factor_nonzeros();
      const auto t_solve = Clock::now();
      q = s.asDiagonal() * lu.solve(s.asDiagonal() * f);
      out.relative_residual = std::max(out.relative_residual, residual_of(M, *q));
      out.seconds_solve += seconds_since(t_solve);
      return {};
    };
    std::optional<Eigen::MatrixXd> q;
    if (const std::string why = solve_lu(H, q); !why.empty()) return fail(ResponseStatus::not_positive_definite, why);
    out.C = VoigtMatrix::Constant(nv, nv, kNaN);
    out.C_moduli = nan_moduli(dim);
    out.B = stress_strain_tensor(kept, &dofs, *q, strains, out.stress, out.volume, dim);
    out.B_antisymmetry = antisymmetry(out.B);
    if (out.mobilised_contacts > 0) {  // the same network with its mobilised contacts sliding
      std::vector<ContactStiffness> sliding = kept;
      const std::vector<ContactStiffness> slid = linearise_own_springs(system, records, options.mobilised_tolerance, true);
      std::size_t k = 0;
      for (const ContactStiffness& c : slid)
        if (!net.removed[c.i] && !net.removed[c.j]) sliding[k++].sliding = c.sliding;
      std::optional<Eigen::MatrixXd> q_sliding;
      out.sliding_message = solve_lu(assemble(sliding), q_sliding);
      if (out.sliding_message.empty()) {
        out.sliding_message = "ok";
        out.B_sliding = stress_strain_tensor(sliding, &dofs, *q_sliding, strains, out.stress, out.volume, dim);
        out.B_sliding_moduli = moduli_of(out.B_sliding, dim);
      } else {
        out.B_sliding = VoigtMatrix::Constant(nv, nv, kNaN);
        out.B_sliding_moduli = nan_moduli(dim);
      }
    }
    out.B_moduli = moduli_of(out.B, dim);
    out.has_negative_modulus = out.B_moduli.has_negative;
    out.message = "ok";
    if (options.keep_relaxation) {
      out.relaxation = *q;
      out.relaxation_dofs = dofs;
    }
    return out;
  }

  const Eigen::MatrixXd A_network = affine_energy_matrix(kept, strains);
  const Eigen::SparseMatrix<double> Hs = s.asDiagonal() * H * s.asDiagonal();
  const auto t_factor = Clock::now();
  ShiftedSolveSettings settings;
  settings.solver = options.solver;
  settings.cg_tolerance = kResponseCgTolerance;
  settings.max_factor_flops = out.rotations ? kResponseMaxFactorFlops : 0.0;
  ShiftedSolver solver(Hs, dim, settings);
  out.solver = linear_solver_name(solver.solver());
  out.factor_flops = solver.factor_flops();
  std::optional<Eigen::MatrixXd> x = solver.solve(0.0, s.asDiagonal() * f);
  if (solver.solver() == LinearSolver::conjugate_gradient) {
    out.seconds_solve = seconds_since(t_factor);
    out.cg_iterations = solver.cg_iterations();
    if (!x)
      return fail(ResponseStatus::not_converged,
                  fmt::format("stiffness matrix ({} dofs, {} grains, {} contacts): conjugate gradients {} after {} "
                              "iterations, short of a relative residual of {:.0e}{}",
                              dofs.count, out.network_grains, kept.size(),
                              solver.cg_curvature_failed()
                                  ? "met a direction of zero or negative curvature (a floppy network, or modes made "
                                    "unstable by the prestress)"
                                  : "reached their iteration cap",
                              out.cg_iterations, kResponseCgTolerance,
                              out.factor_flops > 0.0
                                  ? fmt::format(" (the direct factorisation was set aside: {:.3g} operations as analysed)",
                                                out.factor_flops)
                                  : std::string()));
  } else {
    out.seconds_factorize = seconds_since(t_factor);
    const SparseCholesky& chol = solver.cholesky();
    if (!x) {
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
                  fmt::format("stiffness matrix ({} dofs) is numerically singular: pivot ratio {:.3g} < {:.3g} (a "
                              "floppy mode or an unremoved rattler)",
                              dofs.count, out.pivot_ratio, options.min_pivot_ratio));
  }

  const Eigen::MatrixXd q = s.asDiagonal() * *x;
  out.relative_residual = residual_of(H, q);
  out.C = (A_network - f.transpose() * q) / out.volume;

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

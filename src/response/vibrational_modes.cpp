#include "response/vibrational_modes.h"

#include <fmt/format.h>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymEigsShiftSolver.h>
#include <Spectra/SymEigsSolver.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "measure/contacts.h"
#include "response/contact_network.h"
#include "response/sparse_cholesky.h"

// LAPACK's divide-and-conquer symmetric eigensolver (column-major).
extern "C" void dsyevd_(const char* jobz, const char* uplo, const int* n, double* a, const int* lda, double* w,
                        double* work, const int* lwork, int* iwork, const int* liwork, int* info);

namespace granpack {

namespace {

// The whole spectrum of the dense symmetric matrix A (overwritten by its eigenvectors).
Eigen::VectorXd dense_eigen(Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd w(n);
  int info = 0, lwork = -1, liwork = -1, iwork_query = 0;
  double work_query = 0.0;
  dsyevd_("V", "U", &n, A.data(), &n, w.data(), &work_query, &lwork, &iwork_query, &liwork, &info);
  lwork = static_cast<int>(work_query);
  liwork = iwork_query;
  std::vector<double> work(static_cast<std::size_t>(lwork));
  std::vector<int> iwork(static_cast<std::size_t>(liwork));
  dsyevd_("V", "U", &n, A.data(), &n, w.data(), work.data(), &lwork, iwork.data(), &liwork, &info);
  if (info != 0) throw PhysicsError(fmt::format("LAPACK dsyevd failed (info {}) on a {} x {} matrix", info, n, n));
  return w;
}

// y = (D - sigma I)^-1 x through one CHOLMOD factorisation (Spectra's shift-solve interface).
class ShiftInvertOperator {
 public:
  using Scalar = double;
  explicit ShiftInvertOperator(const Eigen::SparseMatrix<double>& D) : D_(D) {}
  Eigen::Index rows() const { return D_.rows(); }
  Eigen::Index cols() const { return D_.cols(); }
  void set_shift(double sigma) {
    Eigen::SparseMatrix<double> I(D_.rows(), D_.cols());
    I.setIdentity();
    const Eigen::SparseMatrix<double> shifted = D_ - sigma * I;
    if (chol_.factorize(shifted) != SparseCholesky::Status::ok)
      throw PhysicsError(fmt::format("modes: the shifted mass-weighted stiffness matrix ({} dofs) is not positive "
                                       "definite (failed at column {}): the network has unstable modes",
                                       D_.rows(), chol_.failed_column()));
  }
  void perform_op(const double* x_in, double* y_out) const {
    const Eigen::Map<const Eigen::VectorXd> x(x_in, D_.rows());
    Eigen::Map<Eigen::VectorXd>(y_out, D_.rows()) = chol_.solve(x);
  }

 private:
  const Eigen::SparseMatrix<double>& D_;
  SparseCholesky chol_;
};

// Per mode, (sum_g w_g)^2 / (N sum_g w_g^2) with w_g the squared norm of grain g's components.
Eigen::VectorXd participation_ratios(const Eigen::MatrixXd& vectors, const DofMap& dofs, std::size_t network_grains) {
  Eigen::VectorXd pr(vectors.cols());
  for (Eigen::Index m = 0; m < vectors.cols(); ++m) {
    double sum = 0.0, sum_sq = 0.0;
    for (std::size_t g = 0; g < dofs.index.size(); ++g) {
      if (!dofs.active[g]) continue;
      double w = 0.0;
      for (int c : dofs.index[g])
        if (c >= 0) w += vectors(c, m) * vectors(c, m);
      sum += w;
      sum_sq += w * w;
    }
    pr(m) = sum_sq > 0.0 ? sum * sum / (static_cast<double>(network_grains) * sum_sq) : 0.0;
  }
  return pr;
}

}  // namespace

bool VibrationalModes::vibrates(Eigen::Index k) const {
  const bool roll = static_cast<std::size_t>(k) < strut_roll.size() && strut_roll[static_cast<std::size_t>(k)];
  return eigenvalues(k) > zero_tolerance && !roll;
}

const char* to_string(ModesMethod m) {
  switch (m) {
    case ModesMethod::automatic: return "automatic";
    case ModesMethod::dense: return "dense";
    case ModesMethod::lanczos: return "lanczos";
  }
  return "unknown";
}

VibrationalModes vibrational_modes(const System& system, const ModesOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const ContactLaw& law = system.law();
  const double alpha = network_alpha(law, options.alpha, "modes");
  if (options.count < 1) throw InputError(fmt::format("modes count = {}: must be >= 1", options.count));
  if (!(options.lanczos_tolerance > 0.0 && options.lanczos_tolerance < 1e-3))
    throw InputError(fmt::format("modes lanczos tolerance = {}: must lie in (0, 1e-3)", options.lanczos_tolerance));

  const bool own = options.springs == Springs::own;
  if (own && !law.has_tangential())
    throw InputError("modes with the packing's own springs: its law has no tangential part (use fresh springs)");
  if (own && options.alpha && *options.alpha != law.alpha)
    throw InputError(fmt::format("modes with the packing's own springs: alpha = {} is the law's ({})", *options.alpha, law.alpha));

  VibrationalModes out;
  out.springs = options.springs;
  const ContactNetwork net = contact_network(system, alpha, options.antiparallel_tolerance, !own);
  std::vector<ContactStiffness> kept = net.kept;
  if (own) {  // every kept contact again, with its stored force (sticking)
    kept.clear();
    for (const ContactStiffness& c : linearise_own_springs(system, net.records, kMobilisedTolerance, false))
      if (!net.removed[c.i] && !net.removed[c.j]) kept.push_back(c);
    out.struts = net.rolling_modes.size();
  }
  const Particles& p = system.particles();
  out.dim = system.dim();
  out.alpha = alpha;
  out.rotations = net.rotations;
  out.grains = system.size();
  out.network_grains = net.network_grains();
  out.network_contacts = kept.size();
  out.rattlers = net.rattlers + net.rolling;
  out.volume = system.cell().volume();
  if (out.network_grains < 2 || kept.empty())
    throw InputError(fmt::format("modes: no rigid network: {} of {} grains and {} contacts remain after removing "
                                 "rattlers ({})",
                                 out.network_grains, out.grains, kept.size(), net.rattler_rule));
  out.expected_zero_modes = static_cast<std::size_t>(out.dim) + net.spin_axes.size();

  const DofMap dofs = DofMap::build(out.dim, out.rotations, system.size(), net.removed, false);
  out.dofs = static_cast<std::size_t>(dofs.count);
  Eigen::VectorXd inv_sqrt_mass(dofs.count);
  for (std::size_t g = 0; g < system.size(); ++g) {
    if (!dofs.active[g]) continue;
    out.network_mass += p.mass[g];
    for (int c = 0; c < 6; ++c) {
      const int k = dofs.index[g][c];
      if (k < 0) continue;
      const double m = c < 3 ? p.mass[g] : p.inertia[g] / (p.radius[g] * p.radius[g]);
      inv_sqrt_mass(k) = 1.0 / std::sqrt(m);
    }
  }
  Eigen::SparseMatrix<double> H = stiffness_matrix(kept, dofs);
  if (own) {
    out.stiffness_antisymmetry = antisymmetry(H);
    H = Eigen::SparseMatrix<double>(0.5 * (H + Eigen::SparseMatrix<double>(H.transpose())));
  }
  const Eigen::SparseMatrix<double> D = inv_sqrt_mass.asDiagonal() * H * inv_sqrt_mass.asDiagonal();
  const double scale = D.diagonal().maxCoeff();
  out.zero_tolerance = 1e-9 * scale;

  out.method = options.method;
  if (out.method == ModesMethod::automatic)
    out.method = dofs.count <= options.dense_dof_limit ? ModesMethod::dense : ModesMethod::lanczos;
  const int wanted = options.count + static_cast<int>(out.expected_zero_modes + out.struts);
  if (out.method == ModesMethod::lanczos && wanted >= dofs.count) out.method = ModesMethod::dense;

  Eigen::MatrixXd vectors;
  if (out.method == ModesMethod::dense) {
    vectors = Eigen::MatrixXd(D);
    out.eigenvalues = dense_eigen(vectors);
    out.whole_spectrum = true;
  } else {
    ShiftInvertOperator op(D);
    const int ncv = std::min(dofs.count, std::max(2 * wanted + 1, wanted + 20));
    Spectra::SymEigsShiftSolver<ShiftInvertOperator> solver(op, wanted, ncv, -1e-7 * scale);
    solver.init();
    const Eigen::Index found = solver.compute(Spectra::SortRule::LargestMagn, 1000, options.lanczos_tolerance,
                                              Spectra::SortRule::SmallestAlge);
    out.converged = solver.info() == Spectra::CompInfo::Successful;
    if (!out.converged)
      out.message = fmt::format("Lanczos did not converge: {} of {} modes after 1000 restarts", found, wanted);
    out.eigenvalues = solver.eigenvalues();
    vectors = solver.eigenvectors();
    // Spectra returns the order asked for (ascending); make sure of it.
    std::vector<Eigen::Index> order(static_cast<std::size_t>(out.eigenvalues.size()));
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<Eigen::Index>(k);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return out.eigenvalues(a) < out.eigenvalues(b); });
    Eigen::VectorXd sorted(out.eigenvalues.size());
    Eigen::MatrixXd sorted_vectors(vectors.rows(), vectors.cols());
    for (std::size_t k = 0; k < order.size(); ++k) {
      sorted(static_cast<Eigen::Index>(k)) = out.eigenvalues(order[k]);
      sorted_vectors.col(static_cast<Eigen::Index>(k)) = vectors.col(order[k]);
    }
    out.eigenvalues = sorted;
    vectors = std::move(sorted_vectors);
  }
  if (out.whole_spectrum) {
    out.highest_eigenvalue = out.eigenvalues(out.eigenvalues.size() - 1);
  } else if (options.highest) {
    Spectra::SparseSymMatProd<double> product(D);
    Spectra::SymEigsSolver<Spectra::SparseSymMatProd<double>> top(product, 1, std::min(dofs.count, 20));
    top.init();
    top.compute(Spectra::SortRule::LargestAlge, 1000, 1e-6);
    if (top.info() != Spectra::CompInfo::Successful) {
      out.converged = false;
      out.message = "Lanczos did not converge on the highest mode";
    } else {
      out.highest_eigenvalue = top.eigenvalues()(0);
    }
  }
  // The struts' roll: of the lowest (expected zero + struts) modes, those
  // with more than half of their weight on the struts' dofs.
  std::vector<bool> strut(system.size(), false);
  for (const ContactNetwork::RollingMode& r : net.rolling_modes) strut[r.grain] = true;
  const auto on_struts = [&](Eigen::Index m) {
    double weight = 0.0;
    for (std::size_t g = 0; g < system.size(); ++g)
      if (strut[g])
        for (int c : dofs.index[g])
          if (c >= 0) weight += vectors(c, m) * vectors(c, m);
    return weight > 0.5 * vectors.col(m).squaredNorm();
  };
  out.strut_roll.assign(static_cast<std::size_t>(out.eigenvalues.size()), false);
  for (Eigen::Index k = 0; k < out.eigenvalues.size(); ++k) {
    const bool zero = std::abs(out.eigenvalues(k)) <= out.zero_tolerance;
    if (zero) ++out.zero_modes;
    else if (out.eigenvalues(k) < 0.0) ++out.unstable_modes;
    if (static_cast<std::size_t>(k) < out.expected_zero_modes + out.struts && out.struts > 0 && on_struts(k)) {
      ++out.strut_modes;
      out.strut_roll[static_cast<std::size_t>(k)] = true;
      out.strut_mode_bound = std::max(out.strut_mode_bound, std::abs(out.eigenvalues(k)));
      if (!zero && out.eigenvalues(k) < 0.0) ++out.unstable_strut_modes;
    }
  }
  out.participation = participation_ratios(vectors, dofs, out.network_grains);
  if (options.keep_vectors) out.vectors = std::move(vectors);
  out.dof_map = dofs;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace granpack

namespace granpack {

double highest_frequency_squared_bound(const System& system, double alpha) {
  const Particles& p = system.particles();
  const std::vector<ContactStiffness> contacts = linearise_contacts(system, contact_records(system), alpha);
  std::vector<std::array<double, 6>> row(p.size(), std::array<double, 6>{});
  auto mass = [&](std::uint32_t g, int c) { return c < 3 ? p.mass[g] : p.inertia[g] / (p.radius[g] * p.radius[g]); };
  const int components = alpha > 0.0 ? 6 : 3;
  for (const ContactStiffness& c : contacts) {
    const ContactBlock H = contact_hessian(c);
    const std::uint32_t grain[2] = {c.i, c.j};
    for (int a = 0; a < 12; ++a) {
      const int ga = a / 6, ca = a % 6;
      if (ca >= components) continue;
      double sum = 0.0;
      for (int b = 0; b < 12; ++b) {
        const int gb = b / 6, cb = b % 6;
        if (cb >= components) continue;
        sum += std::abs(H(a, b)) / std::sqrt(mass(grain[ga], ca) * mass(grain[gb], cb));
      }
      row[grain[ga]][static_cast<std::size_t>(ca)] += sum;
    }
  }
  double bound = 0.0;
  for (const auto& r : row)
    for (double v : r) bound = std::max(bound, v);
  return bound;
}

double DebyeLaw::count(double omega) const {
  const double pi = std::numbers::pi;
  if (dim == 3) return volume * omega * omega * omega / (6.0 * pi * pi) * (1.0 / std::pow(v_p, 3) + 2.0 / std::pow(v_s, 3));
  return volume * omega * omega / (4.0 * pi) * (1.0 / (v_p * v_p) + 1.0 / (v_s * v_s));
}

double DebyeLaw::debye_frequency(double modes) const { return modes > 0.0 ? std::pow(modes / count(1.0), 1.0 / dim) : 0.0; }

double DebyeLaw::density(double omega) const {
  const double pi = std::numbers::pi;
  if (dim == 3) return volume * omega * omega / (2.0 * pi * pi) * (1.0 / std::pow(v_p, 3) + 2.0 / std::pow(v_s, 3));
  return volume * omega / (2.0 * pi) * (1.0 / (v_p * v_p) + 1.0 / (v_s * v_s));
}

namespace {
// omega* counts as resolved when at least this many occupied bins lie below the peak.
constexpr std::size_t kDebyeBins = 3;

// The vibrating modes' omega, ascending.
std::vector<double> nonzero_omegas(const VibrationalModes& modes) {
  std::vector<double> w;
  for (Eigen::Index k = 0; k < modes.eigenvalues.size(); ++k)
    if (modes.vibrates(k)) w.push_back(std::sqrt(modes.eigenvalues(k)));
  return w;
}
}  // namespace

std::vector<DosBin> density_of_states(const VibrationalModes& modes, int bins) {
  if (bins < 1) throw InputError(fmt::format("density of states: bins = {} must be >= 1", bins));
  const std::vector<double> w = nonzero_omegas(modes);
  std::vector<DosBin> out(static_cast<std::size_t>(bins));
  const double top = w.empty() ? 1.0 : w.back(), width = top / bins;
  for (int b = 0; b < bins; ++b) {
    out[static_cast<std::size_t>(b)].omega_low = b * width;
    out[static_cast<std::size_t>(b)].omega_high = (b + 1) * width;
  }
  for (double x : w) ++out[std::min(static_cast<std::size_t>(x / width), out.size() - 1)].modes;
  for (DosBin& b : out) b.density = static_cast<double>(b.modes) / (static_cast<double>(modes.dofs) * width);
  return out;
}

PlateauOnset plateau_onset(const VibrationalModes& modes, int bins) {
  const std::vector<DosBin> dos = density_of_states(modes, bins);
  PlateauOnset out;
  std::size_t best = dos.size(), occupied_below = 0, occupied = 0;
  for (std::size_t b = 0; b < dos.size(); ++b) {
    if (dos[b].modes == 0) continue;
    const double mid = 0.5 * (dos[b].omega_low + dos[b].omega_high);
    const double reduced = dos[b].density / std::pow(mid, modes.dim - 1);
    if (best == dos.size() || reduced > out.reduced_density) {
      best = b;
      out.reduced_density = reduced;
      occupied_below = occupied;
    }
    ++occupied;
  }
  if (best == dos.size()) {
    out.note = "no nonzero mode";
    return out;
  }
  if (best + 1 == dos.size() && !modes.whole_spectrum) {
    out.note = "the reduced density still rises at the highest computed mode: compute more modes";
  } else if (occupied_below < kDebyeBins) {
    out.omega = dos[best].omega_high;
    out.upper_bound = true;
    out.note = fmt::format("the reduced density peaks within the lowest {} occupied bins: the Debye regime below omega* "
                           "is not resolved (more grains, or more bins), omega* is at most this",
                           kDebyeBins + 1);
  } else {
    out.omega = 0.5 * (dos[best].omega_low + dos[best].omega_high);
    out.note = "ok";
  }
  return out;
}

}  // namespace granpack

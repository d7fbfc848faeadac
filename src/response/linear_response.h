// The exact static (t -> infinity) linear response of a packing (beyond the
// paper; derivation in docs/linear_response.md).
//
// At the reference state, with fresh tangential springs (F_t = 0, the
// paper's moduli protocol) of stiffness alpha k_t (R xi)^(1/2) / 2:
//   1. rattlers are removed (frictionless rule D + 1 contacts for alpha = 0,
//      frictional rule 2 with rotations; with rotations in 3D also grains
//      with two contacts that are not antiparallel, which roll freely);
//   2. H, the stiffness matrix of the network in (u, phi = R theta), is
//      assembled with one grain's translation pinned (global translations);
//   3. H is factorised once (CHOLMOD) and solved for the relaxation q = H^-1 f
//      under the force field f of each of the six unit strains; where the
//      factorisation of a network with rotations would cost more than
//      kResponseMaxFactorFlops, or the factor would not fit the memory,
//      conjugate gradients solve for q instead, to a relative residual of
//      kResponseCgTolerance (response/shifted_solve.h);
//   4. C = (A - f^T H^-1 f) / V, A / V the affine part, and
//      B = C + prestress correction (voigt.h), the stress–strain
//      coefficients a strain step measures (mu_B = mu_C - p/2, K_B = K_C + 2p/3).
// With the packing's own springs (`springs = own`, a frictional packing
// whose stored tangential forces are part of its state; docs/
// linear_response.md "Frictional packings"): the contacts keep their
// tangential forces and the law's k_t, alpha and mu_f; the exact tangent
// of the pair kernel (response/stiffness.h) is non-symmetric, so H is
// factorised by LU (UMFPACK) and B is the stress change itself,
// dsigma/de with the relaxation, not C plus a correction: there is no
// energy (the incremental spring stores none), so C and C_affine are NaN.
// Contacts at the Coulomb limit ("mobilised") answer as sticking in B and
// as sliding (their loading branch) in B_sliding.
// A matrix that cannot be factorised (floppy network, unremoved rattler,
// unstable prestressed mode) or is numerically singular is reported in
// `status` and `message`; C and B are then NaN (the affine parts stay valid).
// The state is used as given: `unbalanced_force_ratio` says how far it is
// from equilibrium (the response assumes force balance).
#pragma once

#include <optional>
#include <string>

#include "dynamics/system.h"
#include "measure/contacts.h"
#include "response/shifted_solve.h"
#include "response/stiffness.h"
#include "response/voigt.h"

namespace granpack {

// The fresh-spring solve (step 3). With rotations the network is far from
// isostatic and conjugate gradients converge; the limit sends to them the
// factorisations that take many minutes (N = 10^5 with rotations:
// 1.2e13-2.3e13 operations and 11-16 GB, unfinished after 16 minutes)
// and keeps the direct one for those that take about a minute or less
// (N = 10^5 without rotations: 2.8e12). Without rotations (alpha = 0) a
// frictionless network sits near isostaticity, where CG does not
// converge at N = 10^5: there the factorisation runs whatever its cost,
// and CG only where the factor does not fit the memory. At the tolerance
// CG's moduli agree with Cholesky's to 1e-12 (N = 10^4)
// (bench/results/2026-12-25-frictional-moduli.md, "N = 10^5 at 1 MPa").
inline constexpr double kResponseMaxFactorFlops = 3e12;
inline constexpr double kResponseCgTolerance = 1e-10;

struct LinearResponseOptions {
  Springs springs = Springs::fresh;
  // The fresh-spring solve: automatic (above), or cholesky / conjugate_gradient outright.
  LinearSolver solver = LinearSolver::automatic;
  // own springs: a contact is mobilised when |F_t| >= (1 - this) mu_f F_n (measure/contacts.h).
  double mobilised_tolerance = kMobilisedTolerance;
  // Tangential stiffness scale in [0, 1]; default: the law's alpha (0 if it
  // has no tangential part). alpha = 0 uses translations only.
  std::optional<double> alpha;
  // Factorisations whose pivot ratio (min/max pivot of the Jacobi-scaled
  // H) is below this are reported ill-conditioned (numerically singular).
  double min_pivot_ratio = 1e-12;
  // Two contacts count as antiparallel (3D, rotations) when |n_1 + n_2| is below this.
  double antiparallel_tolerance = 1e-3;
  // Keep the relaxation field q of each unit strain (`relaxation`, `relaxation_dofs`)
  // for per-contact analyses (response/contact_moduli.h).
  bool keep_relaxation = false;
};

enum class ResponseStatus {
  ok,
  no_rigid_network,       // no grains or no contacts left once rattlers are removed
  not_positive_definite,  // Cholesky broke down: singular (floppy) or indefinite (unstable); own springs: LU singular
  ill_conditioned,        // factorised, but the pivot ratio says numerically singular
  not_converged,          // conjugate gradients met no positive curvature or reached their iteration cap
};
const char* to_string(ResponseStatus s);

struct LinearResponse {
  ResponseStatus status = ResponseStatus::ok;
  std::string message;  // what went wrong, or "ok"
  bool ok() const { return status == ResponseStatus::ok; }

  int dim = 3;
  double alpha = 0.0;
  bool rotations = false;
  Springs springs = Springs::fresh;
  double volume = 0.0;  // [m^3] (2D: [m^2])
  // Voigt tensors (voigt.h conventions) [Pa] (2D: [N/m]). C: second
  // derivative of the energy density (relaxed); B: stress–strain
  // coefficients (relaxed; what the paper measures); *_affine: grains
  // held at the affine positions (all contacts, rattlers included).
  VoigtMatrix C, C_affine, B, B_affine;
  Moduli C_moduli, C_affine_moduli, B_moduli, B_affine_moduli;
  bool has_negative_modulus = false;  // B_moduli.has_negative (flagged, not hidden)
  // Own springs: the size of the antisymmetric parts, |M - M^T|_F / |M|_F,
  // of the network's H and of B (0 for fresh springs, up to round-off);
  // the mobilised contacts of the network, and B with them sliding.
  double stiffness_antisymmetry = 0.0, B_antisymmetry = 0.0;
  std::size_t mobilised_contacts = 0;
  VoigtMatrix B_sliding;  // empty without mobilised contacts
  Moduli B_sliding_moduli;
  std::string sliding_message;  // "ok", or why B_sliding is NaN (with many contacts sliding the network can be floppy)

  Mat3 stress = Mat3::Zero();  // prestress, Love–Weber (with F_t for own springs, else F_t = 0), compressive positive
  double pressure = 0.0;

  // Network
  std::size_t grains = 0, contacts = 0;
  std::size_t rattlers = 0;           // by the coordination rule (`rattler_rule`)
  std::size_t rolling_removed = 0;    // two-contact grains removed as rolling (3D, rotations)
  std::size_t spin_regularised = 0;   // two antiparallel contacts: their free spin is pinned
  std::size_t rolling_regularised = 0;  // own springs: two contacts kept as a strut, their free roll pinned
  std::size_t network_grains = 0, network_contacts = 0, dofs = 0;
  std::string rattler_rule;
  double removed_force_ratio = 0.0;       // max F_n over removed contacts / mean F_n
  double unbalanced_force_ratio = 0.0;    // mean |F| over network grains / mean F_n (with the springs used)
  double torque_ratio = 0.0;              // own springs: mean |tau| / R over network grains / mean F_n
  double ignored_tangential_ratio = 0.0;  // fresh springs: max |F_t| / F_n of the input history (not used)

  // Solver
  double pivot_ratio = 0.0;
  // After a breakdown, the inertia of the Jacobi-scaled H from LDL^T:
  // pivots below 1e-8 of the largest count as zero (floppy modes), the
  // others as negative (unstable modes) or positive; -1: not computed.
  long negative_pivots = -1, zero_pivots = -1;
  double relative_residual = 0.0;  // max over the strains of |H q - f| / |f|
  std::string solver;              // "cholesky", "conjugate_gradient" (fresh springs) or "lu" (own springs)
  int cg_iterations = 0;           // conjugate gradients: iterations of the solve
  double factor_flops = 0.0;       // fresh springs: the Cholesky factorisation's operations, as analysed
  double factor_nonzeros = 0.0;
  double seconds_assemble = 0.0, seconds_factorize = 0.0, seconds_solve = 0.0;

  // With keep_relaxation and ok(): q (dofs x Voigt size), the generalised
  // displacements (u, phi = R theta) [m] of the non-affine relaxation under
  // each unit Voigt strain, indexed by `relaxation_dofs` (inactive grains: removed).
  Eigen::MatrixXd relaxation;
  DofMap relaxation_dofs;
};

LinearResponse linear_response(const System& system, const LinearResponseOptions& options = {});

}  // namespace granpack

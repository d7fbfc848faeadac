// Vibrational modes of a packing (beyond the paper; docs/modes.md): the
// eigenvalues omega^2 of the mass-weighted stiffness matrix
//   D = M^(-1/2) H M^(-1/2)
// of the rigid contact network (response/contact_network.h, rattlers
// removed, nothing pinned), with H in (u, phi = R theta) as in
// response/stiffness.h and M the masses m of the translations and I / R^2
// of the rotations (alpha > 0 only). The whole spectrum comes from LAPACK's
// dsyevd on the dense D; the low end from shift-invert Lanczos (Spectra)
// on a CHOLMOD factorisation of D + s I, s a tiny positive shift, so that
// the zero modes (the global translations, and the free spins of grains
// with two antiparallel contacts) do not make the factor singular.
//
// Springs: fresh (F_t = 0, alpha k_t; the paper's case) or the packing's
// own (a packing held by friction: its stored tangential forces, the
// grains on two contacts kept as struts). The own tangent is not
// symmetric (response/stiffness.h); its modes are those of its symmetric
// part S = (H + H^T) / 2, and `stiffness_antisymmetry` says how far H is
// from S. To first order the antisymmetric part A moves no eigenvalue
// (v.A.v = 0 for every real v): the spectrum of S is that of H up to
// O(|A|^2) (tests/response/test_frictional_response.cpp compares the two).
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/system.h"
#include "response/stiffness.h"

namespace granpack {

enum class ModesMethod { automatic, dense, lanczos };
const char* to_string(ModesMethod m);

struct ModesOptions {
  // Tangential stiffness scale in [0, 1]; default: the law's alpha (0 without a tangential part).
  std::optional<double> alpha;
  Springs springs = Springs::fresh;  // own: alpha is the law's
  ModesMethod method = ModesMethod::automatic;
  // automatic: the whole spectrum (dense) up to this many degrees of freedom, else Lanczos.
  int dense_dof_limit = 3000;
  // Lanczos: the number of modes above the zero modes.
  int count = 200;
  // Lanczos: relative accuracy of each Ritz value of the shifted inverse.
  double lanczos_tolerance = 1e-12;
  double antiparallel_tolerance = 1e-3;  // as in LinearResponseOptions
  bool keep_vectors = false;
  // Also the highest omega^2 of the network (Lanczos on D itself, to
  // relative accuracy 1e-6): dense gives it with the rest.
  bool highest = false;
};

struct VibrationalModes {
  ModesMethod method = ModesMethod::dense;  // the method used
  bool whole_spectrum = false;
  int dim = 3;
  double alpha = 0.0;
  Springs springs = Springs::fresh;
  double stiffness_antisymmetry = 0.0;  // own springs: |H - H^T|_F / |H|_F (the modes are S's)
  std::size_t struts = 0;               // own springs: grains kept on two contacts
  // Own springs: the struts' roll, which moves no contact point: zero but
  // for the prestress, which makes it soft or, for a strut in compression,
  // slightly unstable. Of the lowest expected_zero_modes + struts modes,
  // those with most of their weight on the struts, the largest |omega^2|
  // among them, and how many are unstable (counted in unstable_modes too;
  // those below zero_tolerance count in zero_modes).
  std::size_t strut_modes = 0, unstable_strut_modes = 0;
  double strut_mode_bound = 0.0;  // [1/s^2]
  std::vector<bool> strut_roll;   // per computed mode: one of those
  // A mode of the network's vibrations: omega^2 above zero_tolerance and
  // not a strut's roll (the density of states, omega*, the lowest omega).
  bool vibrates(Eigen::Index k) const;
  bool rotations = false;
  std::size_t grains = 0, network_grains = 0, network_contacts = 0, rattlers = 0, dofs = 0;
  double volume = 0.0;        // [m^3] (2D: [m^2])
  double network_mass = 0.0;  // mass of the network's grains [kg]
  // Ascending omega^2 [1/s^2] (zero modes included) and each mode's
  // participation ratio (sum_g |e_g|^2)^2 / (N_network sum_g |e_g|^4), e_g the
  // grain's part of the mass-weighted eigenvector: 1 for a plane wave,
  // O(1/N) for a mode on a few grains.
  Eigen::VectorXd eigenvalues, participation;
  double highest_eigenvalue = 0.0;  // omega_max^2 [1/s^2]: dense, or with ModesOptions::highest; else 0
  // |omega^2| below zero_tolerance counts as a zero mode; below minus it, as unstable.
  double zero_tolerance = 0.0;
  std::size_t zero_modes = 0, unstable_modes = 0;
  std::size_t expected_zero_modes = 0;  // dim global translations + free spins
  Eigen::MatrixXd vectors;              // with keep_vectors: mass-weighted eigenvectors (columns)
  DofMap dof_map;
  double seconds = 0.0;
  // Lanczos: converged (Spectra's status); dense: true.
  bool converged = true;
  std::string message = "ok";
};

// Throws InputError for bad options or a packing without a network.
VibrationalModes vibrational_modes(const System& system, const ModesOptions& options = {});

// An upper bound on omega_max^2 of every contact (rattlers included) with
// tangential stiffness alpha: the largest row sum of |D| (Gershgorin), built
// contact by contact without assembling D. Velocity Verlet is stable for
// omega_max dt < 2.
double highest_frequency_squared_bound(const System& system, double alpha);

}  // namespace granpack

namespace granpack {

// The Debye law of a medium with sound speeds v_p, v_s in volume V (2D: area):
// the number of acoustic modes below omega,
//   3D: V omega^3 / (6 pi^2) (1 / v_p^3 + 2 / v_s^3),  2D: A omega^2 / (4 pi) (1 / v_p^2 + 1 / v_s^2).
struct DebyeLaw {
  int dim = 3;
  double volume = 0.0, v_p = 0.0, v_s = 0.0;
  double count(double omega) const;
  double density(double omega) const;  // d count / d omega [s]
  double debye_frequency(double modes) const;  // the omega below which `modes` modes lie
};

// Histogram of the nonzero modes' omega in `bins` equal bins from 0 to the
// largest computed omega: density = count / (dofs * width), so that over the
// whole spectrum it integrates to (dofs - zero modes) / dofs.
struct DosBin {
  double omega_low = 0.0, omega_high = 0.0;  // [rad/s]
  double density = 0.0;                      // [s/rad]
  std::size_t modes = 0;
};
std::vector<DosBin> density_of_states(const VibrationalModes& modes, int bins);

// omega*, the onset of the plateau (docs/modes.md): the centre of the bin
// of `bins` (density_of_states) where the reduced density of states
// D(omega) / omega^(D-1) is largest: below it D grows as the Debye law
// omega^(D-1), above it D flattens into the plateau (the boson peak). It
// counts as resolved when three or more occupied bins lie below the peak;
// otherwise the peak bin's upper edge is given as an upper bound.
struct PlateauOnset {
  std::optional<double> omega;   // [rad/s]; none where the computed modes end before the peak
  bool upper_bound = false;      // omega* is at most `omega` (the Debye regime is not resolved)
  double reduced_density = 0.0;  // the peak's D / omega^(D-1)
  std::string note;              // "ok" or why not
};
PlateauOnset plateau_onset(const VibrationalModes& modes, int bins);

}  // namespace granpack

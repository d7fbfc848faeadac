// Sound pulses (protocol/sound_pulse.h, sound_analysis.h) and vibrational
// modes (response/vibrational_modes.h); docs/sound.md and docs/modes.md.
//
// Pulses: an FCC crystal along [100] against the closed-form speeds of its
// dynamical matrix, a random packing at 1 MPa against its own linear
// response, and the linearity check at a small and a large amplitude.
// Modes: dense LAPACK and shift-invert Lanczos agree on the lowest modes,
// the zero modes are the global translations, and the Gershgorin bound
// that sets the pulse's time step lies above the highest mode.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "io/state_file.h"
#include "protocol/sound_analysis.h"
#include "protocol/sound_pulse.h"
#include "response/linear_response.h"
#include "response/response_support.h"
#include "response/vibrational_modes.h"
#include "response/voigt.h"

namespace granpack {
namespace {

const std::string kData = GRANPACK_TEST_DATA;
constexpr double kR = 0.1e-3;           // grain radius of the crystal [m]
constexpr double kOverlapRatio = 1e-3;  // xi / R

// The pulse's time step: the fastest mode turns by 0.2 rad per step (as sound_experiment.h).
double pulse_time_step(const System& s, double alpha) { return 0.2 / std::sqrt(highest_frequency_squared_bound(s, alpha)); }

// FCC along [100] (docs/sound.md "FCC crystal"): the long-wavelength limit
// of the dynamical matrix with 12 central contacts of stiffness k_N and
// force F at distance r (the transverse part of each contact is -F/r), for
// lattice constant a and rho = 4 m / a^3:
//   rho v_L^2 = (2/a)(k_N - F/r),   rho v_T^2 = (1/a)(k_N - 3 F/r).
struct FccSpeeds {
  double longitudinal, transverse;
};
FccSpeeds fcc_speeds(const ContactLaw& law, const System& s) {
  const double xi = kR * kOverlapRatio;
  const double r = 2.0 * kR - 2.0 * xi, a = std::sqrt(2.0) * r;
  const double F = (2.0 / 3.0) * law.k_n * std::sqrt(kR * xi) * xi;
  const double kN = 0.5 * law.k_n * std::sqrt(kR * xi);
  const double rho = 4.0 * s.particles().mass[0] / (a * a * a);
  return {std::sqrt(2.0 / a * (kN - F / r) / rho), std::sqrt(1.0 / a * (kN - 3.0 * F / r) / rho)};
}

// A crystal 120 cells long: room for planes over 5 wavelengths of 16 a.
const System& crystal() {
  static const System s = testing::fcc_crystal({120, 2, 2}, kR, kOverlapRatio, ContactLaw::frictionless(Material{}));
  return s;
}

PulseSettings crystal_pulse(Polarisation pol, double strain) {
  const System& s = crystal();
  const FccSpeeds v = fcc_speeds(s.law(), s);
  const double a = s.cell().matrix()(1, 1) / 2.0;
  PulseSettings ps;
  ps.polarisation = pol;
  ps.strain = strain;
  ps.speed = pol == Polarisation::longitudinal ? v.longitudinal : v.transverse;
  // At 16 a the lattice's dispersion, cos(q a / 4), slows the pulse by 0.5 %.
  ps.wavelength = 16.0 * a;
  ps.slab = 0.5 * a;  // one atomic plane (they lie a/2 apart along [100])
  ps.time_step = pulse_time_step(s, 0.0);
  return ps;
}

TEST(SoundPulse, FccSpeedsAlong100EqualTheClosedForm) {
  for (Polarisation pol : {Polarisation::longitudinal, Polarisation::transverse}) {
    const PulseSettings ps = crystal_pulse(pol, 1e-7);
    const PulseRecord rec = run_pulse(crystal(), ps);
    const Arrivals arr = arrivals(rec);
    std::printf("FCC %s: closed form %.6g m/s, peak %.6g (%+.2e), first break %.6g (%+.2e); %llu steps, %.1f s\n",
                to_string(pol), ps.speed, arr.speed_peak, arr.speed_peak / ps.speed - 1.0, arr.speed_first_break,
                arr.speed_first_break / ps.speed - 1.0, static_cast<unsigned long long>(rec.steps), rec.seconds);
    // Measured: -0.50 % (peak) and -0.42 % (first break), both polarisations:
    // the lattice dispersion at 16 a. The required bound, 1 %.
    EXPECT_NEAR(arr.speed_peak / ps.speed, 1.0, 0.01);
    EXPECT_NEAR(arr.speed_first_break / ps.speed, 1.0, 0.01);
    // The linear response's B along [100] is the same crystal's elasticity.
    const LinearResponse lr = linear_response(crystal());
    const Mat3 gamma = acoustic_tensor(lr.B, 3, Vec3::UnitX());
    const double rho = 4.0 * static_cast<double>(crystal().size()) / 4.0 * crystal().particles().mass[0] /
                       crystal().cell().volume();
    const double v_lr = std::sqrt((pol == Polarisation::longitudinal ? gamma(0, 0) : gamma(1, 1)) / rho);
    EXPECT_NEAR(v_lr / ps.speed, 1.0, 1e-9) << "closed form and linear response disagree";
  }
}

TEST(SoundPulse, LinearityCheckSeparatesSmallFromLargeAmplitudes) {
  // A short pulse of +e and one of -e: mirror images when the response is
  // linear. Hertz contacts at xi/R = 1e-3 are nonlinear in e / (xi/R).
  double error[2];
  const double strains[2] = {1e-7, 3e-4};
  for (int k = 0; k < 2; ++k) {
    PulseSettings ps = crystal_pulse(Polarisation::longitudinal, strains[k]);
    ps.planes_recorded = 4;
    error[k] = linearity_error(run_pulse(crystal(), ps, 1), run_pulse(crystal(), ps, -1), nullptr, 4);
  }
  std::printf("linearity error: %.3g at strain 1e-7, %.3g at 3e-4\n", error[0], error[1]);
  // Measured 8.6e-6 (1e-7) and 0.026 (3e-4): the second-order Hertz term
  // grows as e / (xi / R). The window's limit is 1 %.
  EXPECT_LT(error[0], 1e-3);
  EXPECT_GT(error[1], 0.01);
}

TEST(SoundPulse, RandomPackingAt1MPaMatchesItsLinearResponse) {
  // N = 4000 frictionless glass at 1 MPa in a 48 x 1 x 1 cell (tests/data/README.md).
  io::LoadedState state = io::read_state_file(kData + "/3d_sound_1MPa/packing.h5");
  const System& s = state.system;
  LinearResponseOptions lo;
  lo.keep_relaxation = true;
  const LinearResponse lr = linear_response(s, lo);
  ASSERT_TRUE(lr.ok()) << lr.message;
  double network_mass = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (lr.relaxation_dofs.active[i]) network_mass += s.particles().mass[i];
  const double rho = network_mass / s.cell().volume();
  const Mat3 gamma = acoustic_tensor(lr.B, 3, Vec3::UnitX());
  const double diameter = 2.0 * s.particles().mean_radius();
  for (Polarisation pol : {Polarisation::longitudinal, Polarisation::transverse}) {
    PulseSettings ps;
    ps.polarisation = pol;
    ps.strain = 1e-7;
    ps.speed = std::sqrt((pol == Polarisation::longitudinal ? gamma(0, 0) : gamma(1, 1)) / rho);
    ps.wavelength = 12.0 * diameter;
    ps.slab = diameter;
    ps.time_step = pulse_time_step(s, 0.0);
    // All 24 planes, over 7.3 wavelengths: fitted over the first half only,
    // the near field reads 4 % fast.
    const PulseRecord rec = run_pulse(s, ps);
    const Arrivals arr = arrivals(rec);
    std::printf("random 1 MPa %s: linear response %.6g m/s, pulse peak %.6g (%+.2e); %llu steps, %.1f s\n", to_string(pol),
                ps.speed, arr.speed_peak, arr.speed_peak / ps.speed - 1.0, static_cast<unsigned long long>(rec.steps),
                rec.seconds);
    // Measured +1.3 % (longitudinal) and -1.0 % (transverse), from dispersion
    // and scattering at 12 diameters; the required bound, 3 %.
    EXPECT_NEAR(arr.speed_peak / ps.speed, 1.0, 0.03);
  }
}

// Dense and Lanczos on the N = 150 reference packings.
void expect_lanczos_matches_dense(const std::string& name, double alpha) {
  io::LoadedState state = io::read_state_file(kData + "/" + name + "/packing.h5");
  ModesOptions dense, lanczos;
  dense.alpha = lanczos.alpha = alpha;
  dense.method = ModesMethod::dense;
  lanczos.method = ModesMethod::lanczos;
  lanczos.count = 50;
  const VibrationalModes d = vibrational_modes(state.system, dense), l = vibrational_modes(state.system, lanczos);
  ASSERT_TRUE(l.converged) << l.message;
  ASSERT_EQ(l.eigenvalues.size(), 50 + static_cast<Eigen::Index>(l.expected_zero_modes));
  const double largest = d.eigenvalues.maxCoeff();
  double worst = 0.0;
  for (Eigen::Index k = 0; k < l.eigenvalues.size(); ++k)
    worst = std::max(worst, std::abs(l.eigenvalues(k) - d.eigenvalues(k)) / largest);
  std::printf("%s alpha %.0f: %zu dofs, lowest 50 modes, max |Lanczos - dense| / largest = %.2e; bound / largest = %.3g\n",
              name.c_str(), alpha, d.dofs, worst,
              highest_frequency_squared_bound(state.system, alpha) / largest);
  EXPECT_LT(worst, 1e-8);  // the required bound; measured 2.8e-15 to 1.0e-13
  EXPECT_EQ(d.zero_modes, d.expected_zero_modes);
  EXPECT_EQ(d.unstable_modes, 0u);
  EXPECT_GE(highest_frequency_squared_bound(state.system, alpha), largest);
  // The modes are normalised: a participation ratio lies in (0, 1].
  EXPECT_GT(d.participation.minCoeff(), 0.0);
  EXPECT_LE(d.participation.maxCoeff(), 1.0 + 1e-12);
}

TEST(VibrationalModes, LanczosMatchesDenseFrictionless) { expect_lanczos_matches_dense("3d_frictionless", 0.0); }
TEST(VibrationalModes, LanczosMatchesDenseWithRotations) { expect_lanczos_matches_dense("3d_frictionless", 1.0); }
TEST(VibrationalModes, LanczosMatchesDense2D) { expect_lanczos_matches_dense("2d_frictionless", 0.0); }

TEST(VibrationalModes, FccZeroModesAreTheTranslations) {
  // A perfect crystal has exactly the 3 global translations at zero, and its
  // highest frequency is that of the [100] zone boundary or below the bound.
  const System s = testing::fcc_crystal(2, kR, kOverlapRatio, ContactLaw::frictionless(Material{}));
  const VibrationalModes m = vibrational_modes(s);
  EXPECT_EQ(m.zero_modes, 3u);
  EXPECT_EQ(m.unstable_modes, 0u);
  EXPECT_TRUE(m.whole_spectrum);
}

// Synthetic spectra in 3D: N(omega) modes below omega, D = dN/domega.
VibrationalModes synthetic_modes(const std::function<double(double)>& count, double top, int n) {
  VibrationalModes m;
  m.dim = 3;
  m.whole_spectrum = true;
  m.dofs = static_cast<std::size_t>(n);
  m.zero_tolerance = 1e-30;
  m.eigenvalues.resize(n);
  // omega_k solves count(omega) = k + 1/2 (bisection: count rises).
  for (int k = 0; k < n; ++k) {
    double lo = 0.0, hi = top;
    for (int it = 0; it < 100; ++it) (count(0.5 * (lo + hi)) < k + 0.5 ? lo : hi) = 0.5 * (lo + hi);
    m.eigenvalues(k) = 0.25 * (lo + hi) * (lo + hi);
  }
  return m;
}

TEST(VibrationalModes, PlateauOnsetIsThePeakOfTheReducedDensity) {
  // D ~ omega^3 up to omega0 = 1, then a plateau at the same height, over
  // 8000 modes up to omega = 10: D / omega^2 rises as omega, then falls as
  // omega^-2, so it peaks at omega0, with three occupied bins of 0.25 below.
  const double n = 8000.0, top = 10.0, c = n / (0.25 + (top - 1.0));
  const auto rise_then_flat = [&](double w) { return c * (w < 1.0 ? w * w * w * w / 4.0 : 0.25 + (w - 1.0)); };
  const PlateauOnset found = plateau_onset(synthetic_modes(rise_then_flat, top, 8000), 40);
  ASSERT_TRUE(found.omega);
  EXPECT_FALSE(found.upper_bound) << found.note;
  EXPECT_NEAR(*found.omega, 1.0, 0.25);  // the centre of a bin next to omega0
  // A plateau from the lowest mode on: the peak is the first bin, an upper bound.
  const auto flat = [&](double w) { return n * w / top; };
  const PlateauOnset bound = plateau_onset(synthetic_modes(flat, top, 8000), 40);
  ASSERT_TRUE(bound.omega);
  EXPECT_TRUE(bound.upper_bound);
  EXPECT_LE(*bound.omega, 0.25 + 1e-12);
}

}  // namespace
}  // namespace granpack

// The paper's elastic moduli by strain steps (docs/physics.md
// "Elastic moduli by strain steps"; Eqs. (31), (32), (33);
// one step: strain_step.h), for one alpha and a list of amplitudes d.
//
// The equilibrium state gets the moduli law (fresh springs alpha k_t, large
// mu_f) and is first settled at fixed cell (damped dynamics) below the
// tolerance the steps will reach, so that what relaxes after a step is the
// response to the step and not the residue of the preparation. Then, for
// each d, with +d and -d (tension positive strain and stress, tau = -sigma):
//   uniaxial a      de_aa = d:              column a of B,  M_aa = Dtau_aa / d,
//                                           K_UCT = M_aa - (4/3) mu     (Eq. (33))
//   simple shear ab de_ab = de_ba = d:      mu = Dtau_ab / (2d)         (Eq. (31))
//   pure shear      de_xx = -de_yy = d:     mu = (Dtau_xx - Dtau_yy)/(4d) (Eq. (32))
// The D uniaxial and D(D-1)/2 simple shears are the columns of the Voigt
// tensor B (the stress–strain coefficients a step measures; Wallace:
// it is B, not the energy's C). K and mu are read from it exactly as the
// linear response reads its B (response/voigt.h `moduli_of`: K the
// isotropic projection (1/D^2) sum M_iikk, mu the isotropic shear average,
// every direction listed, the softest shear, negative ones flagged), so the
// two methods are compared on the same definitions; for an isotropic
// packing K equals Eq. (33)'s and mu the mean of the shear tests.
// The mean of +d and -d is the central difference (B); each sign is also
// reported. Affine ("MD AM"): the same from the stress right after the step.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "io/checkpoint_sink.h"
#include "protocol/strain_step.h"
#include "response/voigt.h"

namespace granpack {

struct ModuliSettings {
  double alpha = 1.0;
  TangentialLaw tangential = TangentialLaw::Mindlin;  // or Appendix A's microslip
  double friction = kModuliFriction;                  // mu_f during the steps
  bool own_springs = false;  // the packing's own springs (strain_step.h ModuliLaw): alpha and tangential unused
  std::vector<double> strains{1e-6};  // amplitudes d > 0
  StrainStepSettings step;
  // Amplitudes whose K and mu, from +d and from -d alone, are within this
  // of the mean at the smallest d form the linear window.
  double window_tolerance = 0.01;
};

struct StrainTest {
  std::string name;  // "uniaxial xx", "simple xy", "pure xx-yy"
  Mat3 strain;       // for d = 1
};
std::vector<StrainTest> strain_tests(int dim);

struct TestResult {
  std::string name;
  double plus = 0.0, minus = 0.0, mean = 0.0;  // relaxed modulus of the test [Pa] (uniaxial: K_UCT)
  double affine = 0.0;                          // affine modulus (mean of +-d)
  bool converged = false;
  std::uint64_t steps = 0;                      // relaxation steps, +d and -d together
  double force_ratio = 0.0, torque_ratio = 0.0;  // at the end, the larger of +d and -d
  // Contacts at the Coulomb limit before the steps and after each of +d, -d.
  std::size_t mobilised_before = 0, mobilised_plus = 0, mobilised_minus = 0;
};

struct AmplitudeResult {
  double strain = 0.0;
  VoigtMatrix B, B_plus, B_minus, B_affine;  // tension positive [Pa] (2D: [N/m])
  Moduli relaxed, plus, minus, affine;
  std::vector<TestResult> tests;
  bool converged = false;
  double plus_minus_difference = 0.0;  // max over K, mu of |X(+d) - X(-d)| / |X|
};

struct ElasticModuli {
  double alpha = 0.0;
  int dim = 3;
  Mat3 reference_stress = Mat3::Zero();  // settled, compressive positive
  double pressure = 0.0;
  bool settled = false;
  std::uint64_t settle_steps = 0;
  double settle_tolerance = 0.0;
  std::vector<AmplitudeResult> amplitudes;  // in the order given
  std::size_t headline = 0;                 // the smallest amplitude
  std::vector<double> linear_window;        // amplitudes agreeing with it, each sign (window_tolerance)
  bool converged = false;                   // every relaxation reached its tolerance
  bool has_negative = false;                // a relaxed or affine modulus is negative (flagged, not clipped)
  const AmplitudeResult& main() const { return amplitudes.at(headline); }
};

// Sees every finished step (test name, amplitude, sign +-1, the step with its trace).
using ModuliObserver = std::function<void(const std::string& test, double d, int sign, const StrainStepResult&)>;

// What a checkpoint of a moduli run holds (protocol/strain_step_moduli_checkpoint.h).
struct ModuliResume {
  nlohmann::json progress;
  std::optional<System> live;            // the checkpoint's live state (moved from)
  std::map<std::string, System> extras;  // "reference": the settled state, inside a step
};

// With `sink`, offers a checkpoint at every safe point (before each strain
// step and at every check of each relaxation); with `resume`, continues a
// checkpointed run, first replaying the finished steps to the observer.
ElasticModuli elastic_moduli(const System& packing, const ModuliSettings& settings, const ModuliObserver& observer = {},
                             CheckpointSink* sink = nullptr, ModuliResume* resume = nullptr);

}  // namespace granpack

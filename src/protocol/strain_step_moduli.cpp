#include "protocol/strain_step_moduli.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>

#include "core/error.h"
#include "protocol/strain_step_moduli_checkpoint.h"
#include "protocol/relaxation.h"

namespace granpack {

namespace {

// Tension-positive Voigt vector of a stress change (compressive-positive input).
Eigen::VectorXd tension_change(const Mat3& after, const Mat3& before, int dim) {
  Eigen::VectorXd v(voigt_size(dim));
  for (int I = 0; I < v.size(); ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    v(I) = -(after(i, j) - before(i, j));
  }
  return v;
}

// Engineering Voigt vector of a strain.
Eigen::VectorXd voigt_strain(const Mat3& e, int dim) {
  Eigen::VectorXd v(voigt_size(dim));
  for (int I = 0; I < v.size(); ++I) {
    const auto [i, j] = voigt_pair(dim, I);
    v(I) = i == j ? e(i, j) : 2.0 * e(i, j);
  }
  return v;
}

// The larger of the force and torque ratios right after an affine step of
// `strain` (sets the settling tolerance).
double ratio_after_step(const System& state, const Mat3& strain) {
  System probe = state;
  for (auto& x : probe.particles().position) x = (Mat3::Identity() + strain) * x;
  probe.cell().deform(strain);
  StepIncrement inc;
  inc.strain = strain;
  inc.has_strain = true;
  probe.compute_forces(inc);
  return current_balance(probe).worst();
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), std::numeric_limits<double>::min()); }

}  // namespace

std::vector<StrainTest> strain_tests(int dim) {
  std::vector<StrainTest> t;
  for (int I = 0; I < voigt_size(dim); ++I) {
    const bool shear = I >= dim;
    t.push_back({(shear ? "simple " : "uniaxial ") + voigt_name(dim, I), (shear ? 2.0 : 1.0) * unit_voigt_strain(dim, I)});
  }
  Mat3 pure = Mat3::Zero();
  pure(0, 0) = 1.0;
  pure(1, 1) = -1.0;
  t.push_back({"pure xx-yy", pure});
  return t;
}

ElasticModuli elastic_moduli(const System& packing, const ModuliSettings& s, const ModuliObserver& observer, CheckpointSink* sink,
                             ModuliResume* resume) {
  if (s.strains.empty()) throw InputError("strain-step moduli: no amplitude given");
  const int dim = packing.dim(), nv = voigt_size(dim);
  const double k_factor = 2.0 - 2.0 / dim;  // K = M_aa - (4/3) mu in 3D, M_aa - mu in 2D
  const std::vector<StrainTest> tests = strain_tests(dim);

  ElasticModuli out;
  out.alpha = s.alpha;
  out.dim = dim;
  out.headline = static_cast<std::size_t>(std::min_element(s.strains.begin(), s.strains.end()) - s.strains.begin());

  // Checkpoints: the live state and the progress (protocol/strain_step_moduli_checkpoint.h).
  ModuliProgress pr;
  std::optional<System> state;
  ResumedRelaxation resumed_step;
  bool resuming_step = false;
  if (resume != nullptr) {
    pr = progress_from<ModuliProgress>(resume->progress);
    if (pr.phase == "steps" && pr.in_relaxation) {
      state = std::move(resume->extras.at("reference"));
      resumed_step = {std::move(resume->live), pr.partial, pr.point};
      resuming_step = true;
    } else {
      state = std::move(resume->live);
    }
  } else {
    state = moduli_state(packing, {s.alpha, s.tangential, s.friction, s.own_springs});
    pr.settle_tolerance = std::max(s.step.relative_tolerance * ratio_after_step(*state, s.strains[out.headline] * tests[0].strain),
                                   s.step.force_tolerance);
  }
  auto progress_at = [&](bool in_relaxation, const StrainStepResult& partial, const RelaxationPoint& point) {
    ModuliProgress p = pr;
    p.in_relaxation = in_relaxation;
    p.partial = partial;
    p.point = point;
    return progress_json(p);
  };
  if (pr.phase == "settle") {
    const bool mid_settle = resume != nullptr && pr.in_relaxation;
    if (!mid_settle) checkpoint_if_due(sink, *state, [&] { return progress_at(false, {}, {}); });
    pr.settled = settle(
        *state, s.step, pr.settle_tolerance, &pr.settle_steps,
        [&](const System& relaxing, const StrainStepResult&, const RelaxationPoint& point) {
          checkpoint_if_due(sink, relaxing, [&] { return progress_at(true, {}, point); });
        },
        mid_settle ? pr.point.steps : 0);
    pr.reference_stress = state->last_forces().stress;
    pr.phase = "steps";
  }
  out.settle_tolerance = pr.settle_tolerance;
  out.settled = pr.settled;
  out.settle_steps = pr.settle_steps;
  out.reference_stress = pr.reference_stress;
  out.pressure = out.reference_stress.trace() / dim;
  out.converged = out.settled;

  // Every strain step, in the order amplitude, test, +d then -d; a resumed
  // run first replays the finished ones to the observer.
  auto step_of = [&](std::size_t q) {
    const std::size_t t = (q / 2) % tests.size();
    const int sign = q % 2 == 0 ? 1 : -1;
    return std::tuple{t, sign, s.strains[q / (2 * tests.size())]};
  };
  if (observer)
    for (std::size_t q = 0; q < pr.results.size(); ++q) {
      const auto [t, sign, d] = step_of(q);
      observer(tests[t].name, d, sign, pr.results[q]);
    }
  for (std::size_t q = pr.results.size(); q < s.strains.size() * tests.size() * 2; ++q) {
    const auto [t, sign, d] = step_of(q);
    if (!resuming_step) checkpoint_if_due(sink, *state, [&] { return progress_at(false, {}, {}); });
    const RelaxationCheck at_check = [&](const System& relaxing, const StrainStepResult& partial, const RelaxationPoint& point) {
      checkpoint_if_due(sink, relaxing, [&] { return progress_at(true, partial, point); }, {{"reference", &*state}});
    };
    StrainStepResult r = strain_step(*state, sign * d * tests[t].strain, s.step, at_check, resuming_step ? &resumed_step : nullptr);
    resuming_step = false;
    if (observer) observer(tests[t].name, d, sign, r);
    pr.results.push_back(std::move(r));
  }

  for (std::size_t ai = 0; ai < s.strains.size(); ++ai) {
    const double d = s.strains[ai];
    AmplitudeResult a;
    a.strain = d;
    a.converged = true;
    a.B_plus = a.B_minus = a.B_affine = VoigtMatrix::Zero(nv, nv);
    struct Raw {
      Eigen::VectorXd relaxed[2], affine[2];
    };
    std::vector<Raw> raw(tests.size());
    for (std::size_t t = 0; t < tests.size(); ++t) {
      TestResult tr;
      tr.name = tests[t].name;
      tr.converged = true;
      for (int k = 0; k < 2; ++k) {
        const int sign = k == 0 ? 1 : -1;
        const StrainStepResult& r = pr.results[(ai * tests.size() + t) * 2 + static_cast<std::size_t>(k)];
        raw[t].relaxed[k] = tension_change(r.stress_relaxed, r.stress_before, dim) / (sign * d);
        raw[t].affine[k] = tension_change(r.stress_affine, r.stress_before, dim) / (sign * d);
        tr.converged = tr.converged && r.converged;
        tr.steps += r.steps;
        tr.force_ratio = std::max(tr.force_ratio, r.unbalanced_final);
        tr.torque_ratio = std::max(tr.torque_ratio, r.torque_final);
        tr.mobilised_before = r.mobilised_before;
        (sign > 0 ? tr.mobilised_plus : tr.mobilised_minus) = r.mobilised_after;
      }
      a.converged = a.converged && tr.converged;
      a.tests.push_back(tr);
      // Uniaxial and simple shear tests are the columns of B (per unit engineering strain).
      const Eigen::VectorXd e = voigt_strain(tests[t].strain, dim);
      Eigen::Index I = 0;
      if (e.cwiseAbs().maxCoeff(&I) == e.cwiseAbs().sum()) {
        a.B_plus.col(I) = raw[t].relaxed[0] / e(I);
        a.B_minus.col(I) = raw[t].relaxed[1] / e(I);
        a.B_affine.col(I) = 0.5 * (raw[t].affine[0] + raw[t].affine[1]) / e(I);
      }
    }
    a.B = 0.5 * (a.B_plus + a.B_minus);
    a.relaxed = moduli_of(a.B, dim);
    a.plus = moduli_of(a.B_plus, dim);
    a.minus = moduli_of(a.B_minus, dim);
    a.affine = moduli_of(a.B_affine, dim);
    // Each test's own modulus (Eqs. (33), (31), (32)) from its stress changes.
    for (std::size_t t = 0; t < tests.size(); ++t) {
      auto modulus = [&](const Eigen::VectorXd& v, double mu) {
        const Eigen::VectorXd e = voigt_strain(tests[t].strain, dim);
        if (tests[t].name.starts_with("uniaxial")) {
          Eigen::Index I = 0;
          e.cwiseAbs().maxCoeff(&I);
          return v(I) - k_factor * mu;
        }
        if (tests[t].name.starts_with("simple")) return v.dot(e) / e.squaredNorm();  // Dtau_ab / (2d)
        return 0.25 * (v(0) - v(1));                                                 // (Dtau_xx - Dtau_yy) / (4d)
      };
      TestResult& tr = a.tests[t];
      tr.plus = modulus(raw[t].relaxed[0], a.plus.shear);
      tr.minus = modulus(raw[t].relaxed[1], a.minus.shear);
      tr.mean = 0.5 * (tr.plus + tr.minus);
      tr.affine = modulus(0.5 * (raw[t].affine[0] + raw[t].affine[1]), a.affine.shear);
      out.has_negative = out.has_negative || tr.mean < 0.0 || tr.affine < 0.0;
    }
    a.plus_minus_difference = std::max(std::abs(a.plus.bulk - a.minus.bulk) / std::abs(a.relaxed.bulk),
                                       std::abs(a.plus.shear - a.minus.shear) / std::abs(a.relaxed.shear));
    out.has_negative = out.has_negative || a.relaxed.has_negative || a.affine.has_negative;
    out.converged = out.converged && a.converged;
    out.amplitudes.push_back(std::move(a));
  }
  const AmplitudeResult& h = out.main();
  // In the window, each sign on its own gives the moduli of the smallest d.
  for (const auto& a : out.amplitudes) {
    bool inside = true;
    for (const Moduli* m : {&a.plus, &a.minus})
      inside = inside && relative(m->bulk, h.relaxed.bulk) <= s.window_tolerance &&
               relative(m->shear, h.relaxed.shear) <= s.window_tolerance;
    if (inside) out.linear_window.push_back(a.strain);
  }
  return out;
}

}  // namespace granpack

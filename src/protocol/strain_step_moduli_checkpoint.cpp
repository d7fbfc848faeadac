#include "protocol/strain_step_moduli_checkpoint.h"

#include "protocol/checkpoint_json.h"

namespace granpack {

using nlohmann::json;

namespace {

json step_json(const StrainStepResult& r) {
  json trace = json::array();
  for (const auto& s : r.trace) trace.push_back({s.step, s.time, mat3_json(s.stress)});
  return {{"strain", mat3_json(r.strain)},
          {"stress_before", mat3_json(r.stress_before)},
          {"stress_affine", mat3_json(r.stress_affine)},
          {"stress_relaxed", mat3_json(r.stress_relaxed)},
          {"trace", trace},
          {"converged", r.converged},
          {"steps", r.steps},
          {"unbalanced_after_step", number_json(r.unbalanced_after_step)},
          {"unbalanced_final", number_json(r.unbalanced_final)},
          {"torque_after_step", number_json(r.torque_after_step)},
          {"torque_final", number_json(r.torque_final)},
          {"tolerance", number_json(r.tolerance)}};
}

StrainStepResult step_from(const json& j) {
  StrainStepResult r;
  r.strain = mat3_from(j.at("strain"));
  r.stress_before = mat3_from(j.at("stress_before"));
  r.stress_affine = mat3_from(j.at("stress_affine"));
  r.stress_relaxed = mat3_from(j.at("stress_relaxed"));
  for (const auto& s : j.at("trace")) r.trace.push_back({s.at(0).get<std::uint64_t>(), s.at(1).get<double>(), mat3_from(s.at(2))});
  r.converged = j.at("converged");
  r.steps = j.at("steps");
  r.unbalanced_after_step = number_from(j.at("unbalanced_after_step"));
  r.unbalanced_final = number_from(j.at("unbalanced_final"));
  r.torque_after_step = number_from(j.at("torque_after_step"));
  r.torque_final = number_from(j.at("torque_final"));
  r.tolerance = number_from(j.at("tolerance"));
  return r;
}

}  // namespace

json moduli_progress_json(const ModuliProgress& p) {
  json results = json::array();
  for (const auto& r : p.results) results.push_back(step_json(r));
  json j{{"phase", p.phase},
         {"settle_tolerance", number_json(p.settle_tolerance)},
         {"settled", p.settled},
         {"settle_steps", p.settle_steps},
         {"reference_stress", mat3_json(p.reference_stress)},
         {"results", results},
         {"in_relaxation", p.in_relaxation}};
  if (p.in_relaxation) {
    j["partial"] = step_json(p.partial);
    j["point"] = {{"steps", p.point.steps},
                  {"next_sample", p.point.next_sample},
                  {"last_stress", mat3_json(p.point.last_stress)},
                  {"window_start", p.point.window_start},
                  {"window_stress", mat3_json(p.point.window_stress)},
                  {"stress_settled", p.point.stress_settled}};
  }
  return j;
}

ModuliProgress moduli_progress_from(const json& j) {
  ModuliProgress p;
  p.phase = j.at("phase");
  p.settle_tolerance = number_from(j.at("settle_tolerance"));
  p.settled = j.at("settled");
  p.settle_steps = j.at("settle_steps");
  p.reference_stress = mat3_from(j.at("reference_stress"));
  for (const auto& r : j.at("results")) p.results.push_back(step_from(r));
  p.in_relaxation = j.at("in_relaxation");
  if (p.in_relaxation) {
    p.partial = step_from(j.at("partial"));
    const json& pt = j.at("point");
    p.point = {pt.at("steps").get<std::uint64_t>(), pt.at("next_sample").get<std::uint64_t>(), mat3_from(pt.at("last_stress")),
               pt.at("window_start").get<std::uint64_t>(), mat3_from(pt.at("window_stress")), pt.at("stress_settled").get<bool>()};
  }
  return p;
}

}  // namespace granpack

#include "protocol/preparation_checkpoint.h"

#include "protocol/checkpoint_json.h"

namespace granpack {

using nlohmann::json;

namespace {

json trajectory_json(const std::vector<TrajectoryPoint>& points) {
  json a = json::array();
  for (const auto& t : points)
    a.push_back({t.step, t.stage, number_json(t.pressure), number_json(t.phi), number_json(t.Z), number_json(t.Z_nonrattler),
                 number_json(t.unbalanced_force_ratio)});
  return a;
}

std::vector<TrajectoryPoint> trajectory_from(const json& a) {
  std::vector<TrajectoryPoint> out;
  for (const auto& t : a)
    out.push_back({t.at(0).get<std::uint64_t>(), t.at(1).get<std::string>(), number_from(t.at(2)), number_from(t.at(3)),
                   number_from(t.at(4)), number_from(t.at(5)), number_from(t.at(6))});
  return out;
}

}  // namespace

json progress_json(const PreparationProgress& p) {
  const PreparationResult& r = p.result;
  json jammed = json::array();
  for (const auto& [e, pressure] : p.jammed) jammed.push_back({e, pressure});
  json j{{"stage", p.stage},
         {"steps", r.steps},
         {"compression_increments", r.compression_increments},
         {"rejected_increments", r.rejected_increments},
         {"trajectory", trajectory_json(r.trajectory)},
         {"increment", p.increment},
         {"strain", p.strain},
         {"unjammed_strain", p.unjammed_strain},
         {"jammed", jammed},
         {"bulk_stiffness", number_json(p.bulk_stiffness)},
         {"servo_step", p.servo_step},
         {"servo_forces", forces_json(p.servo_forces)},
         {"fire", fire_json(p.fire)},
         {"fire_forces", forces_json(p.fire_forces)},
         {"fire_started", p.fire_started},
         {"fire_stage", p.fire_stage},
         {"newton_iterations", r.newton_iterations},
         {"round_off_floor", r.round_off_floor},
         {"in_relaxation", p.in_relaxation}};
  if (p.in_relaxation)
    j["relaxation"] = {{"steps", p.relaxation.steps}, {"fire", fire_json(p.relaxation.fire)},
                       {"forces", forces_json(p.relaxation.forces)}, {"settle_reference", p.relaxation.settle_reference}};
  return j;
}

PreparationProgress preparation_progress_from(const json& j) {
  PreparationProgress p;
  p.stage = j.at("stage");
  p.result.steps = j.at("steps");
  p.result.compression_increments = j.at("compression_increments");
  p.result.rejected_increments = j.at("rejected_increments");
  p.result.trajectory = trajectory_from(j.at("trajectory"));
  p.increment = j.at("increment");
  p.strain = j.at("strain");
  p.unjammed_strain = j.at("unjammed_strain");
  for (const auto& e : j.at("jammed")) p.jammed.push_back({e.at(0).get<double>(), e.at(1).get<double>()});
  p.bulk_stiffness = number_from(j.at("bulk_stiffness"));
  p.servo_step = j.at("servo_step");
  p.servo_forces = forces_from(j.at("servo_forces"));
  p.fire = fire_from(j.at("fire"));
  p.fire_forces = forces_from(j.at("fire_forces"));
  p.fire_started = j.at("fire_started");
  p.fire_stage = j.at("fire_stage");
  p.result.newton_iterations = j.at("newton_iterations");
  p.result.round_off_floor = j.at("round_off_floor");
  p.in_relaxation = j.at("in_relaxation");
  if (p.in_relaxation) {
    const json& r = j.at("relaxation");
    p.relaxation.steps = r.at("steps");
    p.relaxation.fire = fire_from(r.at("fire"));
    p.relaxation.forces = forces_from(r.at("forces"));
    p.relaxation.settle_reference = r.at("settle_reference");
  }
  return p;
}

json settings_json(const PreparationSettings& s) {
  return {{"target_pressure", s.target_pressure},
          {"protocol", s.protocol == PrepProtocol::Servo ? "servo" : "relax"},
          {"relaxer", s.relaxer == Relaxer::Fire ? "fire" : "damped"},
          {"cell", to_string(s.cell)},
          {"backbone_floor", s.backbone_floor},
          {"fire_force_tolerance", s.fire_force_tolerance},
          {"fire_stress_tolerance", s.fire_stress_tolerance},
          {"newton_polish", s.newton_polish},
          {"time_step", s.time_step},
          {"damping", {s.damping.translational, s.damping.rotational}},
          {"compression_rate", s.compression_rate},
          {"initial_increment", s.initial_increment},
          {"overshoot_factor", s.overshoot_factor},
          {"stage_force_tolerance", s.stage_force_tolerance},
          {"settle_tolerance", s.settle_tolerance},
          {"pressure_tolerance", s.pressure_tolerance},
          {"force_tolerance", s.force_tolerance},
          {"servo_closure_per_step", s.servo_closure_per_step},
          {"max_steps", s.max_steps}};
}

PreparationSettings preparation_settings_from(const json& j) {
  PreparationSettings s;
  s.target_pressure = j.at("target_pressure");
  s.protocol = j.at("protocol") == "relax" ? PrepProtocol::Relax : PrepProtocol::Servo;
  s.relaxer = j.at("relaxer") == "fire" ? Relaxer::Fire : Relaxer::Damped;
  s.cell = cell_freedom_from(j.at("cell"));
  s.backbone_floor = j.at("backbone_floor");
  s.fire_force_tolerance = j.at("fire_force_tolerance");
  s.fire_stress_tolerance = j.at("fire_stress_tolerance");
  s.newton_polish = j.at("newton_polish");
  s.time_step = j.at("time_step");
  s.damping = {j.at("damping").at(0).get<double>(), j.at("damping").at(1).get<double>()};
  s.compression_rate = j.at("compression_rate");
  s.initial_increment = j.at("initial_increment");
  s.overshoot_factor = j.at("overshoot_factor");
  s.stage_force_tolerance = j.at("stage_force_tolerance");
  s.settle_tolerance = j.at("settle_tolerance");
  s.pressure_tolerance = j.at("pressure_tolerance");
  s.force_tolerance = j.at("force_tolerance");
  s.servo_closure_per_step = j.at("servo_closure_per_step");
  s.max_steps = j.at("max_steps");
  return s;
}

}  // namespace granpack

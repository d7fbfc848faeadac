#include "protocol/strain_step_moduli_checkpoint.h"

namespace granpack {

using nlohmann::json;

void to_json(json& j, const StressSample& s) { j = std::tuple(s.step, s.time, s.stress); }

void from_json(const json& j, StressSample& s) { std::tie(s.step, s.time, s.stress) = j.get<std::tuple<std::uint64_t, double, Mat3>>(); }

void to_json(json& j, const ModuliProgress& p) {
  j = static_cast<const ModuliStage&>(p);
  if (!p.in_relaxation) return;
  j["partial"] = p.partial;
  j["point"] = p.point;
}

void from_json(const json& j, ModuliProgress& p) {
  j.get_to(static_cast<ModuliStage&>(p));
  if (!p.in_relaxation) return;
  j.at("partial").get_to(p.partial);
  j.at("point").get_to(p.point);
}

}  // namespace granpack

#include "protocol/preparation_checkpoint.h"

namespace granpack {

using nlohmann::json;

void to_json(json& j, const TrajectoryPoint& t) {
  j = std::tuple(t.step, t.stage, t.pressure, t.phi, t.Z, t.Z_nonrattler, t.unbalanced_force_ratio);
}

void from_json(const json& j, TrajectoryPoint& t) {
  std::tie(t.step, t.stage, t.pressure, t.phi, t.Z, t.Z_nonrattler, t.unbalanced_force_ratio) =
      j.get<std::tuple<std::uint64_t, std::string, double, double, double, double, double>>();
}

void to_json(json& j, const PreparationProgress& p) {
  j = static_cast<const PreparationLoop&>(p);
  j.update(json(static_cast<const PreparationCounters&>(p.result)));
  if (p.in_relaxation) j["relaxation"] = p.relaxation;
}

void from_json(const json& j, PreparationProgress& p) {
  j.get_to(static_cast<PreparationLoop&>(p));
  j.get_to(static_cast<PreparationCounters&>(p.result));
  if (p.in_relaxation) j.at("relaxation").get_to(p.relaxation);
}

}  // namespace granpack

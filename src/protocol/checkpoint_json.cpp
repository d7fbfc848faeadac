#include "protocol/checkpoint_json.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace granpack {

using nlohmann::json;

json number_json(double x) {
  if (std::isfinite(x)) return x;
  return std::isnan(x) ? "nan" : (x > 0.0 ? "inf" : "-inf");
}

double number_from(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (s == "inf") return INFINITY;
  if (s == "-inf") return -INFINITY;
  throw InputError("checkpoint progress: '" + s + "' is not a number");
}

json mat3_json(const Mat3& m) {
  json a = json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.push_back(number_json(m(r, c)));
  return a;
}

Mat3 mat3_from(const json& j) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = number_from(j.at(static_cast<std::size_t>(3 * r + c)));
  return m;
}

json forces_json(const ForceSummary& f) {
  return {{"stress", mat3_json(f.stress)}, {"contacts", f.contacts}, {"max_overlap_ratio", number_json(f.max_overlap_ratio)},
          {"max_contact_frequency2", number_json(f.max_contact_frequency2)}};
}

ForceSummary forces_from(const json& j) {
  ForceSummary f;
  f.stress = mat3_from(j.at("stress"));
  f.contacts = j.at("contacts").get<std::size_t>();
  f.max_overlap_ratio = number_from(j.at("max_overlap_ratio"));
  f.max_contact_frequency2 = number_from(j.at("max_contact_frequency2"));
  return f;
}

json fire_json(const EnthalpyFireState& s) {
  return {{"dt", s.dt},
          {"last_dt", s.last_dt},
          {"alpha", s.alpha},
          {"iteration", s.iteration},
          {"last_negative", s.last_negative},
          {"negatives_in_row", s.negatives_in_row},
          {"cell_velocity", mat3_json(s.cell_velocity)}};
}

EnthalpyFireState fire_from(const json& j) {
  EnthalpyFireState s;
  s.dt = j.at("dt");
  s.last_dt = j.at("last_dt");
  s.alpha = j.at("alpha");
  s.iteration = j.at("iteration");
  s.last_negative = j.at("last_negative");
  s.negatives_in_row = j.at("negatives_in_row");
  s.cell_velocity = mat3_from(j.at("cell_velocity"));
  return s;
}

}  // namespace granpack

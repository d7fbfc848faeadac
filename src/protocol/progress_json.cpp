#include "protocol/progress_json.h"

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

json fire_json(const FireState& s) {
  const FireParameters& p = s.parameters;
  return {{"dt", s.dt}, {"dt_max", s.dt_max}, {"alpha", s.alpha}, {"positive_steps", s.positive_steps},
          {"n_min", p.n_min}, {"f_inc", p.f_inc}, {"f_dec", p.f_dec}, {"alpha_start", p.alpha_start},
          {"f_alpha", p.f_alpha}, {"dt_max_factor", p.dt_max_factor}};
}

FireState fire_from(const json& j) {
  FireParameters p;
  p.n_min = j.at("n_min");
  p.f_inc = j.at("f_inc");
  p.f_dec = j.at("f_dec");
  p.alpha_start = j.at("alpha_start");
  p.f_alpha = j.at("f_alpha");
  p.dt_max_factor = j.at("dt_max_factor");
  FireState s(j.at("dt").get<double>(), p);
  s.dt_max = j.at("dt_max");
  s.alpha = j.at("alpha");
  s.positive_steps = j.at("positive_steps");
  return s;
}

}  // namespace granpack

#include "protocol/checkpoint_json.h"

#include <cmath>
#include <limits>

namespace granpack {

using nlohmann::json;

void to_json(json& j, CellFreedom c) { j = to_string(c); }
void from_json(const json& j, CellFreedom& c) { c = cell_freedom_from(j.get<std::string>()); }
void to_json(json& j, const GlobalDamping& d) { j = {d.translational, d.rotational}; }
void from_json(const json& j, GlobalDamping& d) { d = {j.at(0).get<double>(), j.at(1).get<double>()}; }

json with_nonfinite_as_text(json j) {
  if (j.is_structured()) {
    for (json& element : j) element = with_nonfinite_as_text(std::move(element));
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    const double x = j.get<double>();
    j = std::isnan(x) ? "nan" : (x > 0.0 ? "inf" : "-inf");
  }
  return j;
}

json with_nonfinite_as_numbers(json j) {
  if (j.is_structured()) {
    for (json& element : j) element = with_nonfinite_as_numbers(std::move(element));
  } else if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "nan") j = std::numeric_limits<double>::quiet_NaN();
    else if (s == "inf") j = std::numeric_limits<double>::infinity();
    else if (s == "-inf") j = -std::numeric_limits<double>::infinity();
  }
  return j;
}

}  // namespace granpack

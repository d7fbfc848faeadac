// JSON of a protocol's progress in a checkpoint (io/checkpoint_sink.h): the
// state structs of the protocols serialise themselves with nlohmann's
// NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE (a key per member, named as the
// member), Mat3 as its nine entries row by row. Doubles round-trip exactly
// through nlohmann's shortest representation; non-finite values, which JSON
// lacks, are written as the strings "nan", "inf" and "-inf"
// (progress_json and progress_from do that for the whole document).
#pragma once

#include <nlohmann/json.hpp>

#include "dynamics/enthalpy_fire.h"
#include "dynamics/system.h"
#include "protocol/enthalpy_minimization.h"
#include "protocol/newton_polish.h"
#include "protocol/relaxation.h"

namespace nlohmann {

template <>
struct adl_serializer<granpack::Mat3> {
  static void to_json(json& j, const granpack::Mat3& m) {
    j = json::array();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) j.push_back(m(r, c));
  }
  static void from_json(const json& j, granpack::Mat3& m) {
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m(r, c) = j.at(static_cast<std::size_t>(3 * r + c)).get<double>();
  }
};

}  // namespace nlohmann

namespace granpack {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ForceSummary, stress, contacts, max_overlap_ratio, max_contact_frequency2)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(EnthalpyFireState, dt, last_dt, alpha, iteration, last_negative, negatives_in_row,
                                   cell_velocity)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(RelaxProgress, steps, fire, forces, settle_reference)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(FireStall, window_start, log_sum, checks, previous_mean_log)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(NewtonProgress, iteration, floor, lm_shift, solves_in_iteration, previous_ratio, best,
                                   within_floor_ratio)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(PolishProgress, fire_tolerance, in_fire, newton)
NLOHMANN_JSON_SERIALIZE_ENUM(Relaxer, {{Relaxer::Damped, "damped"}, {Relaxer::Fire, "fire"}})

// A cell freedom by its name (dynamics/enthalpy_fire.h to_string); a
// damping as [translational, rotational].
void to_json(nlohmann::json& j, CellFreedom c);
void from_json(const nlohmann::json& j, CellFreedom& c);
void to_json(nlohmann::json& j, const GlobalDamping& d);
void from_json(const nlohmann::json& j, GlobalDamping& d);

// Every non-finite number of `j` as its string, and back (a string "nan",
// "inf" or "-inf" is read as the number it names).
nlohmann::json with_nonfinite_as_text(nlohmann::json j);
nlohmann::json with_nonfinite_as_numbers(nlohmann::json j);

// A progress struct as a checkpoint stores it, and back.
template <class Progress>
nlohmann::json progress_json(const Progress& progress) {
  return with_nonfinite_as_text(nlohmann::json(progress));
}
template <class Progress>
Progress progress_from(const nlohmann::json& j) {
  return with_nonfinite_as_numbers(j).get<Progress>();
}

}  // namespace granpack

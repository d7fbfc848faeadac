// The static forces of a configuration, as `granpack forces` reports them
// and granpack.Packing's contacts() and measures() return them: the
// contacts evaluated with the stored history, the measures
// (measure/packing_measures.h) and the one verdict on equilibrium
// (measure/recorded_verdict.h).
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "io/state_file.h"
#include "measure/contacts.h"
#include "measure/recorded_verdict.h"

namespace granpack {

struct ForcesReport {
  std::vector<ContactRecord> contacts;
  PackingMeasures measures;
  EquilibriumVerdict verdict;
  nlohmann::json summary;  // measures_json with "input" and "equilibrium"
};

// Gives `system` its static forces with its stored history, then measures
// and judges it (`file` names it).
ForcesReport forces_report(System& system, const io::RunRecord& record, const std::string& file,
                           const EquilibriumTolerances& tolerances);

// The measures of the packing's forces as they are (as prepare reports them).
nlohmann::json packing_measures_json(const System& system);

// The contacts of the packing, evaluated statically with its history.
std::vector<ContactRecord> static_contacts(const System& system);

}  // namespace granpack

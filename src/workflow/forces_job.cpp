#include "workflow/forces_job.h"

#include "dynamics/integrator.h"
#include "measure/measures_json.h"

namespace granpack {

ForcesReport forces_report(System& system, const io::RunRecord& record, const std::string& file,
                           const EquilibriumTolerances& tolerances) {
  prime_forces(system);
  ForcesReport r;
  r.contacts = contact_records(system);
  r.measures = measure_packing(system, r.contacts);
  r.verdict = recorded_verdict(system, r.measures, record, file, tolerances);
  r.summary = measures_json(system, r.measures);
  r.summary["input"] = file;
  r.summary["equilibrium"] = equilibrium_json(r.verdict);
  return r;
}

nlohmann::json packing_measures_json(const System& system) { return measures_json(system, measure_packing(system)); }

std::vector<ContactRecord> static_contacts(const System& system) { return contact_records(system); }

}  // namespace granpack

#include "cli/theory_packing.h"

#include "io/state_file.h"
#include "measure/packing_measures.h"

namespace granpack::cli {

PackingForTheory packing_for_theory(const std::string& path) {
  const io::LoadedState state = io::read_state_file(path);
  const System& system = state.system;
  const auto contacts = contact_records(system);
  const PackingMeasures m = measure_packing(system, contacts);
  PackingForTheory out;
  out.material = state.record.material;
  out.dim = system.dim();
  out.pressure = m.pressure;
  out.phi = m.packing_fraction;
  out.Z_nonrattler = m.coordination.Z_nonrattler;
  out.volume = system.cell().volume();
  const auto& R = system.particles().radius;
  std::vector<theory::GrainContacts> per_grain(system.size());
  for (const auto& c : contacts) {
    if (m.coordination.is_rattler[c.i] || m.coordination.is_rattler[c.j]) continue;
    per_grain[c.i].push_back(theory::hertz_mindlin_contact(out.material, c.normal, R[c.i], R[c.j], c.overlap));
    per_grain[c.j].push_back(theory::hertz_mindlin_contact(out.material, -c.normal, R[c.j], R[c.i], c.overlap));
  }
  for (std::size_t g = 0; g < system.size(); ++g) {
    if (m.coordination.is_rattler[g]) continue;
    out.contacts_per_grain.push_back(static_cast<int>(per_grain[g].size()));
    out.grains.push_back(std::move(per_grain[g]));
  }
  return out;
}

}  // namespace granpack::cli

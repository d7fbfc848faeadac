#include "measure/theory_inputs.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "measure/packing_measures.h"

namespace granpack {

TheoryInputs theory_inputs(const System& system, const Material& material) {
  const auto contacts = contact_records(system);
  const PackingMeasures m = measure_packing(system, contacts);
  TheoryInputs out;
  out.material = material;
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
  double r2 = 0.0;
  for (std::size_t g = 0; g < system.size(); ++g) {
    if (m.coordination.is_rattler[g]) continue;
    r2 += R[g] * R[g];
    out.contacts_per_grain.push_back(static_cast<int>(per_grain[g].size()));
    out.grains.push_back(std::move(per_grain[g]));
  }
  if (out.grains.empty())
    throw InputError(fmt::format("every grain is a rattler ({} grains): no contact network for a theory", system.size()));
  out.phi_nonrattler = m.packing_fraction_nonrattler;
  out.radius = std::sqrt(r2 / static_cast<double>(out.grains.size()));
  return out;
}

}  // namespace granpack

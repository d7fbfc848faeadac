// The vibrational modes of a packing as `granpack modes` reports them and
// granpack.modes returns them (docs/modes.md): the spectrum, the density of
// states beside the Debye law of the packing's own linear response, omega*
// and the summary's fields.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "dynamics/system.h"
#include "response/vibrational_modes.h"

namespace granpack {

struct ModesReport {
  VibrationalModes modes;
  std::optional<DebyeLaw> debye;  // none without a positive shear modulus
  double rho = 0.0;               // network mass / volume [kg/m^3] (2D: kg/m^2)
  std::vector<DosBin> dos;
  PlateauOnset plateau;
  int bins = 40;
};

// bins >= 1 (InputError otherwise).
ModesReport modes_report(const System& packing, const ModesOptions& options, int bins);

// The summary fields (method, counts, zero and unstable modes, Debye, omega*).
nlohmann::json modes_json(const ModesReport& report);

// The Debye density at the centre of each bin, per degree of freedom (as dos's density) [s].
std::optional<double> debye_density_per_dof(const ModesReport& report, const DosBin& bin);

}  // namespace granpack

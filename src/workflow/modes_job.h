// The vibrational modes of a packing as `granpack modes` reports them and
// granpack.modes returns them (docs/modes.md): the spectrum, the density of
// states beside the Debye law of the packing's own linear response, omega*
// and the summary's fields.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dynamics/system.h"
#include "response/vibrational_modes.h"

namespace granpack {

// What a modes run is asked for. Names as on the command line (`granpack modes --help`).
struct ModesRequest {
  std::string method = "automatic";  // automatic | dense | lanczos
  int count = 200;                   // lanczos: modes above the zero modes, 1..100000
  int bins = 40;                     // of the density of states, 1..10000
  std::optional<double> alpha;       // tangential stiffness scale in [0, 1]; none: the packing's law
  std::string springs = "auto";      // auto | fresh | own (workflow/packing_gates.h resolve_springs)
};

struct ModesReport {
  VibrationalModes modes;
  std::optional<DebyeLaw> debye;  // none without a positive shear modulus
  double rho = 0.0;               // network mass / volume [kg/m^3] (2D: kg/m^2)
  std::vector<DosBin> dos;
  PlateauOnset plateau;
  int bins = 40;
};

// Validates the request (InputError naming the option) and computes.
ModesReport modes_report(const System& packing, const ModesRequest& request);

// The summary fields (method, counts, zero and unstable modes, Debye, omega*).
nlohmann::json modes_json(const ModesReport& report);

// The Debye density at the centre of each bin, per degree of freedom (as dos's density) [s].
std::optional<double> debye_density_per_dof(const ModesReport& report, const DosBin& bin);

}  // namespace granpack

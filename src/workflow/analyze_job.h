// The microstructure of a packing as `granpack analyze` reports it and
// granpack.analyze returns it (docs/analysis.md; the paper's Sec. IV H):
// contacts per grain, the normal-force distribution P(f/<f>), the fabric
// tensor, and on request the zeta-network (Eq. (52): mu(zeta) and Z(zeta)
// from the exact linear response) and the force chains (maximum-force paths
// that span the cell, and the network of forces above the mean). The
// command line writes the tables and pictures; Python returns arrays.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "io/force_network_files.h"
#include "io/state_file.h"
#include "measure/equilibrium.h"
#include "workflow/packing_gates.h"

namespace granpack {

struct AnalyzeRequest {
  bool zeta = false, chains = false;
  std::string chain_axis;    // "x", "y" or "z"; empty: the last axis
  double alpha = 1.0;        // zeta: tangential stiffness scale of the response
  double strain = 1e-6;      // zeta: the shear step d of dsigma_xy = 2 mu_xy d
  std::size_t points = 201;  // zeta: cut-offs from 0 to the largest force
  bool force = false;        // zeta on a packing without a rigid backbone or out of balance
  double max_unbalanced = 1e-4;  // zeta: largest force ratio with fresh springs
  EquilibriumTolerances tolerances;
};

struct ZetaRow {
  double zeta_over_mean_force, Z, mu, mu_xy;  // mu [Pa] (2D: N/m)
  std::size_t contacts;
  double dsigma_xy;  // 2 mu_xy d
};

struct ChainNetwork {
  int axis = 2;
  std::vector<io::ForceSegment> chains, network;  // spanning paths; contacts with |F| > <|F|>
  std::vector<io::Bond> bonds;                    // the paths' contacts between grains
};

struct PackingAnalysis {
  nlohmann::json summary;  // summary.json's fields but the wall time
  EquilibriumVerdict verdict;
  ResponseGate gate;
  std::vector<ZetaRow> zeta;           // empty without the zeta-network
  std::optional<ChainNetwork> chains;  // none without the chains
};

// `packing` gets its static forces with the stored history (prime_forces).
// InputError (naming the option) for bad requests, a refused zeta-network
// (NotAtEquilibrium) unless `force`; PhysicsError when the network's linear
// response fails.
PackingAnalysis analyze_packing(System& packing, const io::RunRecord& record, const std::string& file,
                                const AnalyzeRequest& request);

}  // namespace granpack

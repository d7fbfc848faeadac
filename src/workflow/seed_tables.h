// The seed statistics of a reproduction (docs/reproduce.md): for each
// converged packing of its sweeps (DIR/<sweep>/sweep.json), the quantities
// the report shows, read from the files the stages wrote, and their mean
// and standard error over the seeds (theory/statistics.h), per target
// pressure and over the whole sweep. python/figures.py reads them from
// DIR/tables/seeds.json and computes no statistics of its own.
//
// The quantities of a packing, by name:
//   p, phi, Z, Z_nonrattler, rattler_fraction, unbalanced_force_ratio,
//   wall_s                          its run in sweep.json
//   contacts_per_grain_min, _max    the fewest and most contacts of a grain
//                                   with any (prepare's histogram, k > 0)
//   linear/<alpha>/<field>          moduli --method linear (every number of
//                                   the alpha's object: K, mu, K_affine, ...)
//   linear/mean_wall_s              the mean wall time of its alphas
//   linear/K_alpha0_over_alpha1     K(alpha = 0) / K(alpha = 1)
//   emt/<alpha>/<field>             theory emt --in (its "moduli")
//   affine_vs_emt/<alpha>           |mu_affine - mu_EMT| / mu_EMT
//   scema/<alpha>/<field>           theory scema --in (prefactors_of_sqrt_strain),
//                                   and K_change, mu_change: K / K_emt - 1, ...
//   single_particle/<alpha>/<field> theory single-particle --in (its results)
// A quantity enters a mean where the packing has it as a finite number.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>

namespace granpack {

// {"<sweep>": {"by_p_target": [{"p_target", "runs", "quantities": {name:
// {"mean", "standard_error", "n"}}}], "all": {"runs", "quantities"}}}, for
// the sweeps of `dir` that wrote a sweep.json (null for NaN).
nlohmann::json seed_tables(const std::filesystem::path& dir);

// seed_tables(dir) into DIR/tables/seeds.json, atomically.
void write_seed_tables(const std::filesystem::path& dir);

}  // namespace granpack

// The files of `granpack sweep`: runs.csv (one row per
// prepare run), sweep.csv and the "rows" of sweep.json (mean and standard
// error over the converged seeds per (dim, friction, p_target)), and the
// fits with the paper's values beside them (Eqs. (29), (30), (E1), (E2)).
// Pressures in Pa (3D) or N/m (2D); NaN (a standard error of one seed) is
// "nan" in CSV and null in JSON.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "workflow/sweep_table.h"

namespace granpack {

std::string runs_csv(const std::vector<SweepRun>& runs);
std::string sweep_csv(const std::vector<SweepRow>& rows);

nlohmann::json runs_json(const std::vector<SweepRun>& runs);
nlohmann::json rows_json(const std::vector<SweepRow>& rows);
// Per (dim, friction): Z_nonrattler {Z_c, p0, a, sigmas, ...} and phi
// {phi_c, p1, b, ...}, each with "paper" (frictionless only) and the
// differences fit - paper in units of the combined uncertainty.
nlohmann::json fits_json(const std::vector<SweepFits>& fits);

}  // namespace granpack

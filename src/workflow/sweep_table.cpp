#include "workflow/sweep_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <tuple>


namespace granpack {

namespace {

using GroupKey = std::tuple<int, bool, double>;  // dim, frictional, p_target

template <class Field>
MeanSE statistic(const std::vector<const SweepRun*>& runs, Field field) {
  std::vector<double> v;
  for (const SweepRun* r : runs) v.push_back(r->*field);
  return theory::mean_and_standard_error(v);
}

}  // namespace

std::vector<SweepRow> aggregate_runs(const std::vector<SweepRun>& runs) {
  std::map<GroupKey, std::vector<const SweepRun*>> all, converged;
  for (const SweepRun& r : runs) {
    const GroupKey key{r.dim, r.frictional, r.p_target};
    all[key].push_back(&r);
    if (r.converged && r.measured) converged[key].push_back(&r);
  }
  std::vector<SweepRow> rows;
  for (const auto& [key, members] : all) {
    SweepRow row;
    std::tie(row.dim, row.frictional, row.p_target) = key;
    row.runs = members.size();
    const auto& ok = converged[key];
    row.converged = ok.size();
    row.p = statistic(ok, &SweepRun::p);
    row.phi = statistic(ok, &SweepRun::phi);
    row.Z = statistic(ok, &SweepRun::Z);
    row.Z_nonrattler = statistic(ok, &SweepRun::Z_nonrattler);
    row.rattler_fraction = statistic(ok, &SweepRun::rattler_fraction);
    row.unbalanced_force_ratio = statistic(ok, &SweepRun::unbalanced_force_ratio);
    row.wall_s = statistic(ok, &SweepRun::wall_s);
    rows.push_back(row);
  }
  return rows;
}

std::vector<SweepFits> fit_sweep(const std::vector<SweepRow>& rows, std::size_t min_points) {
  std::map<std::pair<int, bool>, std::vector<const SweepRow*>> groups;
  for (const SweepRow& r : rows) groups[{r.dim, r.frictional}].push_back(&r);
  std::vector<SweepFits> out;
  for (const auto& [key, members] : groups) {
    SweepFits f;
    std::tie(f.dim, f.frictional) = key;
    std::vector<const SweepRow*> ok;
    for (const SweepRow* r : members)
      if (r->converged > 0) ok.push_back(r);
    std::sort(ok.begin(), ok.end(), [](const SweepRow* a, const SweepRow* b) { return a->p.mean < b->p.mean; });
    std::vector<double> p, z, z_se, phi, phi_se;
    for (const SweepRow* r : ok) {
      p.push_back(r->p.mean);
      z.push_back(r->Z_nonrattler.mean);
      z_se.push_back(r->Z_nonrattler.standard_error);
      phi.push_back(r->phi.mean);
      phi_se.push_back(r->phi.standard_error);
    }
    if (ok.size() < min_points) {
      f.Z_nonrattler.points = f.phi.points = ok.size();
      f.Z_nonrattler.note = f.phi.note =
          fmt::format("{} converged pressures: need at least {} for a fit", ok.size(), std::max<std::size_t>(min_points, 3));
    } else {
      // Starting exponents: the paper's (3D 0.30 and 0.62, 2D 0.28 and 0.4).
      f.Z_nonrattler = theory::fit_curve(p, z, z_se, f.dim == 3 ? 0.30 : 0.28);
      f.phi = theory::fit_curve(p, phi, phi_se, f.dim == 3 ? 0.62 : 0.4);
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace granpack

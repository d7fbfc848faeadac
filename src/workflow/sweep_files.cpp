#include "workflow/sweep_files.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>

#include "io/json_values.h"
#include "theory/corrected_emt.h"

namespace granpack {

namespace {

const char* friction_word(bool frictional) { return frictional ? "on" : "off"; }
const char* pressure_unit(int dim) { return dim == 3 ? "Pa" : "N/m"; }

nlohmann::json stat_json(const MeanSE& s) {
  return {{"mean", io::finite_or_null(s.mean)}, {"standard_error", io::finite_or_null(s.standard_error)}, {"n", s.n}};
}

// The paper's fit (Eqs. (29), (30), (E1), (E2)) with the 1-sigma of its
// exponent, where given.
struct PaperFit {
  theory::OffsetPowerLaw law;
  double sigma_exponent;
};

std::optional<PaperFit> paper_fit(int dim, bool frictional, bool z) {
  if (frictional) return std::nullopt;
  if (dim == 3) return z ? PaperFit{theory::paper_Z_of_p_3d(), 0.05} : PaperFit{theory::paper_phi_of_p_3d(), 0.06};
  return z ? PaperFit{theory::paper_Z_of_p_2d(), 0.07} : PaperFit{theory::paper_phi_of_p_2d(), 0.1};
}

nlohmann::json curve_json(const CurveFit& c, int dim, bool frictional, bool z) {
  const char* offset = z ? "Z_c" : "phi_c";
  const char* scale = z ? "p0" : "p1";
  const char* exponent = z ? "a" : "b";
  nlohmann::json j = {{"model", z ? "Z_nonrattler = Z_c + (p/p0)^a" : "phi = phi_c + (p/p1)^b"},
                      {"fitted", c.fitted},
                      {"weighted", c.weighted},
                      {"points", c.points},
                      {"dof", c.dof},
                      {"note", c.note},
                      {"scale_unit", pressure_unit(dim)}};
  if (c.points >= 3) {
    const auto& f = c.fit;
    j.update({{offset, io::finite_or_null(f.law.offset)},
              {fmt::format("sigma_{}", offset), io::finite_or_null(f.sigma_offset)},
              {scale, io::finite_or_null(f.law.scale)},
              {fmt::format("sigma_{}", scale), io::finite_or_null(f.sigma_scale)},
              {exponent, io::finite_or_null(f.law.exponent)},
              {fmt::format("sigma_{}", exponent), io::finite_or_null(f.sigma_exponent)},
              {"chi2", io::finite_or_null(f.chi2)},
              {"chi2_per_dof", io::finite_or_null(c.chi2_per_dof)},
              {"iterations", f.iterations},
              {"converged", f.converged}});
  }
  const auto paper = paper_fit(dim, frictional, z);
  if (!paper) {
    j["paper"] = nullptr;
    j["paper_note"] = "the paper gives fits for frictionless packings only";
    return j;
  }
  j["paper"] = {{offset, paper->law.offset},
                {scale, paper->law.scale},
                {exponent, paper->law.exponent},
                {fmt::format("sigma_{}", exponent), paper->sigma_exponent}};
  if (c.fitted) {
    const double combined = std::hypot(c.fit.sigma_exponent, paper->sigma_exponent);
    j["difference"] = {{offset, c.fit.law.offset - paper->law.offset},
                       {fmt::format("{}_ratio", scale), c.fit.law.scale / paper->law.scale},
                       {exponent, c.fit.law.exponent - paper->law.exponent},
                       {fmt::format("{}_in_sigma", exponent),
                        io::finite_or_null((c.fit.law.exponent - paper->law.exponent) / combined)}};
  }
  return j;
}

}  // namespace

std::string runs_csv(const std::vector<SweepRun>& runs) {
  std::string out =
      "name,dim,friction,p_target,seed,exit_code,converged,p,phi,Z,Z_nonrattler,rattler_fraction,unbalanced_force_ratio,"
      "steps,wall_s,note\n";
  for (const SweepRun& r : runs) {
    std::string note = r.note;
    for (char& ch : note)
      if (ch == '"' || ch == '\n') ch = '\'';
    out += fmt::format("{},{},{},{:.10g},{},{},{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{:.6g},{},{:.4g},\"{}\"\n", r.name,
                       r.dim, friction_word(r.frictional), r.p_target, r.seed, r.exit_code, r.converged ? 1 : 0, r.p, r.phi,
                       r.Z, r.Z_nonrattler, r.rattler_fraction, r.unbalanced_force_ratio, r.steps, r.wall_s, note);
  }
  return out;
}

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::string out = "dim,friction,p_target,runs,converged";
  for (const char* q : {"p", "phi", "Z", "Z_nonrattler", "rattler_fraction", "unbalanced_force_ratio", "wall_s"})
    out += fmt::format(",{0}_mean,{0}_se", q);
  out += "\n";
  for (const SweepRow& r : rows) {
    out += fmt::format("{},{},{:.10g},{},{}", r.dim, friction_word(r.frictional), r.p_target, r.runs, r.converged);
    for (const MeanSE* s : {&r.p, &r.phi, &r.Z, &r.Z_nonrattler, &r.rattler_fraction, &r.unbalanced_force_ratio, &r.wall_s})
      out += fmt::format(",{:.10g},{:.4g}", s->mean, s->standard_error);
    out += "\n";
  }
  return out;
}

nlohmann::json runs_json(const std::vector<SweepRun>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const SweepRun& r : runs)
    out.push_back({{"name", r.name}, {"dim", r.dim}, {"friction", friction_word(r.frictional)}, {"p_target", r.p_target},
                   {"seed", r.seed}, {"exit_code", r.exit_code}, {"converged", r.converged}, {"note", r.note},
                   {"p", r.p}, {"phi", r.phi}, {"Z", r.Z}, {"Z_nonrattler", r.Z_nonrattler},
                   {"rattler_fraction", r.rattler_fraction}, {"unbalanced_force_ratio", r.unbalanced_force_ratio},
                   {"steps", r.steps}, {"wall_s", r.wall_s}});
  return out;
}

nlohmann::json rows_json(const std::vector<SweepRow>& rows) {
  nlohmann::json out = nlohmann::json::array();
  for (const SweepRow& r : rows)
    out.push_back({{"dim", r.dim}, {"friction", friction_word(r.frictional)}, {"p_target", r.p_target},
                   {"pressure_unit", pressure_unit(r.dim)}, {"runs", r.runs}, {"converged", r.converged},
                   {"p", stat_json(r.p)}, {"phi", stat_json(r.phi)}, {"Z", stat_json(r.Z)},
                   {"Z_nonrattler", stat_json(r.Z_nonrattler)}, {"rattler_fraction", stat_json(r.rattler_fraction)},
                   {"unbalanced_force_ratio", stat_json(r.unbalanced_force_ratio)}, {"wall_s", stat_json(r.wall_s)}});
  return out;
}

nlohmann::json fits_json(const std::vector<SweepFits>& fits) {
  nlohmann::json out = nlohmann::json::array();
  for (const SweepFits& f : fits)
    out.push_back({{"dim", f.dim},
                   {"friction", friction_word(f.frictional)},
                   {"Z_nonrattler", curve_json(f.Z_nonrattler, f.dim, f.frictional, true)},
                   {"phi", curve_json(f.phi, f.dim, f.frictional, false)}});
  return out;
}

}  // namespace granpack

#include "python/analysis.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>

#include "workflow/analyze_job.h"
#include "python/arguments.h"
#include "python/columns.h"
#include "python/json_to_python.h"
#include "python/packing.h"

namespace granpack::python {

namespace py = pybind11;

namespace {

// Segments as arrays: from, to (n, 3) [m], force (n,) [N], path (n,).
py::dict segment_arrays(const std::vector<io::ForceSegment>& segments) {
  py::dict out;
  out["from"] = vector_column(segments, &io::ForceSegment::from, 3);
  out["to"] = vector_column(segments, &io::ForceSegment::to, 3);
  out["force"] = column(segments, &io::ForceSegment::force);
  out["path"] = column(segments, &io::ForceSegment::path);
  return out;
}

py::dict zeta_arrays(const std::vector<ZetaRow>& rows) {
  py::dict out;
  out["zeta_over_mean_f"] = column(rows, &ZetaRow::zeta_over_mean_force);
  out["Z"] = column(rows, &ZetaRow::Z);
  out["mu"] = column(rows, &ZetaRow::mu);
  out["mu_xy"] = column(rows, &ZetaRow::mu_xy);
  out["contacts"] = column(rows, &ZetaRow::contacts);
  out["dsigma_xy"] = column(rows, &ZetaRow::dsigma_xy);
  return out;
}

py::dict analyze(const py::object& packing_or_path, bool zeta, bool chains, const std::optional<std::string>& chain_axis, double alpha,
                 double strain, std::size_t points, bool force, double max_unbalanced) {
  const py::object held = packing_argument(packing_or_path);
  const Packing& p = held.cast<const Packing&>();
  AnalyzeRequest request;
  request.zeta = zeta;
  request.chains = chains;
  request.chain_axis = chain_axis.value_or("");
  request.alpha = alpha;
  request.strain = strain;
  request.points = points;
  request.force = force;
  request.max_unbalanced = max_unbalanced;
  System packing = p.state.system;  // the Packing stays as read
  PackingAnalysis a;
  {
    const py::gil_scoped_release release;
    a = analyze_packing(packing, p.state.record, p.source, request);
  }
  py::dict out = to_python(a.summary);
  const py::module_ np = py::module_::import("numpy");
  for (const char* table : {"contacts_per_grain", "force_distribution"}) {
    py::dict t = out[table];
    for (const char* column : {"k", "count", "f_over_mean", "P"})
      if (t.contains(column)) t[column] = np.attr("asarray")(t[column]);
  }
  if (zeta) out["zeta"]["table"] = zeta_arrays(a.zeta);
  if (a.chains) {
    out["chains"]["segments"] = segment_arrays(a.chains->chains);
    out["chains"]["network"] = segment_arrays(a.chains->network);
  }
  return out;
}

}  // namespace

void bind_analysis(py::module_& m) {
  m.def("analyze", &analyze, py::arg("packing"), py::arg("zeta") = false, py::arg("chains") = false,
        py::arg("chain_axis") = py::none(), py::arg("alpha") = AnalyzeRequest{}.alpha, py::arg("strain") = AnalyzeRequest{}.strain,
        py::arg("points") = AnalyzeRequest{}.points, py::arg("force") = false,
        py::arg("max_unbalanced") = AnalyzeRequest{}.max_unbalanced,
        "The microstructure of a packing (a granpack.Packing or the path of a packing file), as `granpack analyze` reports it (docs/analysis.md): a dict with Z, "
        "Z_nonrattler, contacts_per_grain (k, count), force_distribution (f_over_mean, P: the normal-force density), "
        "fabric (tensor, anisotropy), the verdict under 'equilibrium'; numpy arrays for the tables. zeta=True: the "
        "zeta-network of Eq. (52) from the exact linear response at alpha, with 'zeta' holding mu_full [Pa] (2D: N/m), "
        "the transition and 'table' (zeta_over_mean_f, Z, mu, mu_xy, contacts, dsigma_xy = 2 mu_xy strain). "
        "chains=True: the maximum-force paths along chain_axis ('x', 'y', 'z'; default the last) that span the cell, "
        "with 'segments' and 'network' (from, to [m], force [N], path). Raises ConvergenceError for a zeta-network of a "
        "packing without a rigid, balanced network (force=True measures it anyway).");
}

}  // namespace granpack::python

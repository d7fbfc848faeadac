#include "python/packing.h"

#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>

#include "core/error.h"
#include "io/packing_output.h"
#include "python/columns.h"
#include "python/json_to_python.h"
#include "workflow/forces_job.h"
#include "workflow/packing_input.h"

namespace granpack::python {

namespace py = pybind11;

namespace {

// A read-only view of `rows` records of `columns` doubles, `stride` bytes
// apart, owned by the Packing `owner` (kept alive by the array).
py::array_t<double> view(const double* first, std::size_t rows, std::size_t columns, std::size_t stride, py::handle owner) {
  py::array_t<double> a =
      columns == 0 ? py::array_t<double>({rows}, {stride}, first, owner)
                   : py::array_t<double>({rows, columns}, {stride, sizeof(double)}, first, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<Index> id_view(const std::vector<Index>& ids, py::handle owner) {
  py::array_t<Index> a({ids.size()}, {sizeof(Index)}, ids.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<double> vectors(const std::vector<Vec3>& v, int dim, py::handle owner) {
  return view(v.empty() ? nullptr : v.front().data(), v.size(), static_cast<std::size_t>(dim), sizeof(Vec3), owner);
}


py::dict contacts(const Packing& p) {
  const std::vector<ContactRecord> c = static_contacts(p.state.system);
  const int d = p.state.system.dim();
  py::dict out;
  out["i"] = column_as<std::int64_t>(c, &ContactRecord::i);
  out["j"] = column_as<std::int64_t>(c, &ContactRecord::j);
  out["branch"] = vector_column(c, &ContactRecord::branch, d);
  out["force"] = vector_column(c, &ContactRecord::force_on_j, d);
  out["tangential_force"] = vector_column(c, &ContactRecord::tangential_force, d);
  out["normal_force"] = column(c, &ContactRecord::normal_force);
  out["overlap"] = column(c, &ContactRecord::overlap);
  return out;
}

}  // namespace

Packing read_packing(const std::string& path, const std::optional<int>& dim, const std::optional<std::string>& config) {
  return {read_packing_input(path, dim, config.value_or(""), {}).state, path};
}

void bind_packing(py::module_& m) {
  py::class_<Packing>(m, "Packing",
                      "A packing read from packing.h5, a LAMMPS dump or data file (granpack.read). SI units: m, kg, s, N, Pa "
                      "(2D: N/m). The arrays ids, positions, radii, masses, velocities and spins are read-only views of the "
                      "packing's own memory (no copy); cell, contacts() and measures() are copies.")
      .def_property_readonly("N", [](const Packing& p) { return p.state.system.size(); }, "number of grains")
      .def_property_readonly("dim", [](const Packing& p) { return p.state.system.dim(); }, "2 or 3")
      .def_property_readonly("source", [](const Packing& p) { return p.source; }, "the file it was read from")
      .def_property_readonly(
          "positions", [](py::object self) {
            const Packing& p = self.cast<const Packing&>();
            return vectors(p.state.system.particles().position, p.state.system.dim(), self);
          },
          "grain centres [m], (N, dim), a read-only view")
      .def_property_readonly(
          "velocities", [](py::object self) {
            const Packing& p = self.cast<const Packing&>();
            return vectors(p.state.system.particles().velocity, p.state.system.dim(), self);
          },
          "peculiar velocities (relative to the cell's affine flow) [m/s], (N, dim), a read-only view")
      .def_property_readonly(
          "spins", [](py::object self) {
            const Packing& p = self.cast<const Packing&>();
            const auto& w = p.state.system.particles().omega;
            if (p.state.system.dim() == 3) return vectors(w, 3, self);
            return view(w.empty() ? nullptr : w.front().data() + 2, w.size(), 0, sizeof(Vec3), self);  // 2D: omega_z
          },
          "angular velocities [1/s]: (N, 3) in 3D, (N,) about z in 2D; a read-only view")
      .def_property_readonly(
          "ids", [](py::object self) { return id_view(self.cast<const Packing&>().state.system.particles().id, self); },
          "stable grain identities (the order of the arrays follows the engine's spatial sorting), (N,), a read-only view")
      .def_property_readonly(
          "radii", [](py::object self) {
            const auto& r = self.cast<const Packing&>().state.system.particles().radius;
            return view(r.data(), r.size(), 0, sizeof(double), self);
          },
          "grain radii [m], (N,), a read-only view")
      .def_property_readonly(
          "masses", [](py::object self) {
            const auto& r = self.cast<const Packing&>().state.system.particles().mass;
            return view(r.data(), r.size(), 0, sizeof(double), self);
          },
          "grain masses [kg], (N,), a read-only view")
      .def_property_readonly(
          "cell", [](const Packing& p) {
            const int d = p.state.system.dim();
            py::array_t<double> H({d, d});
            auto h = H.mutable_unchecked<2>();
            for (int a = 0; a < d; ++a)
              for (int b = 0; b < d; ++b) h(a, b) = p.state.system.cell().matrix()(a, b);
            return H;
          },
          "cell vectors as columns [m], (dim, dim), a copy")
      .def("contacts", &contacts,
           "The contacts as arrays (copies), evaluated statically: i, j (grain indices, i < j), branch (x_j - x_i, minimum "
           "image) [m], force (on grain j) [N], tangential_force (on grain i) [N], normal_force [N], overlap (half overlap "
           "xi) [m].")
      .def(
          "measures", [](const Packing& p) { return to_python(packing_measures_json(p.state.system)); },
          "p, stress, phi, Z, Z_nonrattler, rattler fraction, force and torque ratios, as `granpack prepare` reports them (a dict)")
      .def(
          "write",
          [](const Packing& p, const std::filesystem::path& path) {
            io::write_packing(path, p.state.system, p.state.record, "path");
          },
          py::arg("path"), "Writes the packing: .h5 (granpack state), .dump or .lammpstrj (LAMMPS dump), .data (LAMMPS data), .vtk.")
      .def("__repr__", [](const Packing& p) {
        return fmt::format("<granpack.Packing N={} dim={} from '{}'>", p.state.system.size(), p.state.system.dim(), p.source);
      });
  m.def(
      "read", [](const std::filesystem::path& path, const std::optional<int>& dim, const std::optional<std::string>& config) {
        return read_packing(path.string(), dim, config);
      },
      py::arg("path"), py::arg("dim") = py::none(), py::arg("config") = py::none(),
        "Reads packing.h5, a LAMMPS text dump, or a LAMMPS data file (atom_style sphere; a path ending in .data or .lmp). "
        "A dump or data file carries no law: it comes from `config` (a TOML file; default glass), with the material (a "
        "data file's density is its own); `dim` says whether it is a 2D packing (default: the file's own: 2D where every "
        "grain has z = 0, or where granpack's data file says so).");
}

}  // namespace granpack::python

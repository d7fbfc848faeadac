#include "python/theories.h"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <functional>
#include <map>
#include <type_traits>

#include "core/error.h"
#include "workflow/theory_job.h"
#include "python/arguments.h"
#include "python/json_to_python.h"
#include "python/packing.h"

namespace granpack::python {

namespace py = pybind11;

namespace {

using Setter = std::function<void(TheoryRequest&, const py::handle& value, const std::string& name)>;

template <class T>
const char* expected();
template <>
const char* expected<int>() { return "a whole number"; }
template <>
const char* expected<bool>() { return "True or False"; }
template <>
const char* expected<unsigned long long>() { return "a whole number >= 0"; }
template <>
const char* expected<std::string>() { return "a string"; }
template <>
const char* expected<std::vector<std::pair<double, double>>>() { return "a sequence of (number, number) pairs"; }

template <class T, class Field>
Setter set(Field field) {
  return [field](TheoryRequest& r, const py::handle& v, const std::string& name) {
    if constexpr (std::is_same_v<T, double>)
      r.*field = number_argument(v, name);
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      r.*field = number_list_argument(v, name);
    else
      r.*field = cast_argument<T>(v, name, expected<T>());
  };
}

// The request's fields by their Python names (granpack.theory's arguments).
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> s{
      {"mu_g", set<double>(&TheoryRequest::mu_g)},
      {"nu_g", set<double>(&TheoryRequest::nu_g)},
      {"rho_g", set<double>(&TheoryRequest::rho_g)},
      {"p", set<double>(&TheoryRequest::p)},
      {"phi", set<double>(&TheoryRequest::phi)},
      {"Z", set<double>(&TheoryRequest::Z)},
      {"alpha", set<double>(&TheoryRequest::alpha)},
      {"radius", set<double>(&TheoryRequest::radius)},
      {"dim", set<int>(&TheoryRequest::dim)},
      {"phi_mass", set<double>(&TheoryRequest::phi_mass)},
      {"corrected", set<bool>(&TheoryRequest::corrected)},
      {"Zc", set<double>(&TheoryRequest::Zc)},
      {"p0", set<double>(&TheoryRequest::p0)},
      {"a", set<double>(&TheoryRequest::a)},
      {"phic", set<double>(&TheoryRequest::phic)},
      {"p1", set<double>(&TheoryRequest::p1)},
      {"b", set<double>(&TheoryRequest::b)},
      {"a1", set<double>(&TheoryRequest::a1)},
      {"fit", set<std::vector<std::pair<double, double>>>(&TheoryRequest::fit)},
      {"contacts", set<std::vector<std::pair<double, double>>>(&TheoryRequest::contacts)},
      {"grains", set<int>(&TheoryRequest::grains)},
      {"contacts_per_grain", set<int>(&TheoryRequest::contacts_per_grain)},
      {"directions", set<std::string>(&TheoryRequest::directions)},
      {"seed", set<unsigned long long>(&TheoryRequest::seed)},
      {"alphas", set<std::vector<double>>(&TheoryRequest::alphas)},
      {"K", set<double>(&TheoryRequest::K)},
      {"mu", set<double>(&TheoryRequest::mu)},
      {"v_p", set<double>(&TheoryRequest::vp)},
      {"v_s", set<double>(&TheoryRequest::vs)},
  };
  return s;
}

py::object theory(const std::string& name, const py::dict& arguments, const py::object& packing) {
  static const std::map<std::string, nlohmann::json (*)(const TheoryRequest&)> reports{
      {"emt", emt_report}, {"gap", gap_report}, {"scema", scema_report}, {"single_particle", single_particle_report},
      {"acoustics", acoustics_report}};
  const auto report = reports.find(name);
  if (report == reports.end()) throw InputError(fmt::format("theory '{}': unknown", name));
  TheoryRequest r;
  for (const auto& [key, value] : arguments) {
    if (value.is_none()) continue;
    const std::string k = py::str(key);
    const auto s = setters().find(k);
    if (s == setters().end()) throw InputError(fmt::format("{}: no such argument of granpack.theory.{}", k, name));
    s->second(r, value, k);
  }
  if (!packing.is_none()) {
    const Packing& p = packing.cast<const Packing&>();
    r.packing = theory_inputs(p.state.system, p.state.record.material);
    r.source = p.source;
  }
  return to_python(report->second(r));
}

}  // namespace

void bind_theories(py::module_& m) {
  m.def("_theory", &theory, py::arg("name"), py::arg("arguments"), py::arg("packing") = py::none(),
        "The report of a theory (granpack.theory names the arguments).");
}

}  // namespace granpack::python

#include "io/state_file.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <unordered_set>

#include "core/error.h"
#include "core/memory_estimate.h"
#include "io/atomic_write.h"
#include "io/hdf5_file.h"
#include "io/packing_checks.h"

namespace granpack::io {

namespace {

constexpr const char* kFormat = "granpack-state";

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  return out;
}

std::vector<Vec3> unflatten(const std::vector<double>& flat) {
  std::vector<Vec3> out(flat.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  return out;
}

std::vector<double> matrix_rows(const Mat3& m) {
  std::vector<double> out(9);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = m(r, c);
  return out;
}

Mat3 matrix_from_rows(const std::vector<double>& v) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  return m;
}

void write_law(Hdf5File& f, const ContactLaw& law) {
  f.create_group("/contact_law");
  const std::string g = "/contact_law";
  f.set_attribute(g, "k_n", law.k_n);
  f.set_attribute(g, "k_t", law.k_t);
  f.set_attribute(g, "normal", std::string(law.normal.kind == NormalLaw::Kind::Hertz ? "hertz" : "power"));
  f.set_attribute(g, "normal_coefficient", law.normal.coefficient);
  f.set_attribute(g, "normal_exponent", law.normal.exponent);
  f.set_attribute(g, "tangential", std::string(to_string(law.tangential)));
  f.set_attribute(g, "alpha", law.alpha);
  f.set_attribute(g, "friction", law.friction);
  f.set_attribute(g, "beta_n", law.damping.beta_n);
  f.set_attribute(g, "beta_t", law.damping.beta_t);
  f.set_attribute(g, "brilliantov_A", law.damping.brilliantov_A);
}

ContactLaw read_law(const Hdf5File& f) {
  const std::string g = "/contact_law";
  ContactLaw law;
  law.k_n = f.double_attribute(g, "k_n");
  law.k_t = f.double_attribute(g, "k_t");
  const std::string normal = f.string_attribute(g, "normal");
  if (normal != "hertz" && normal != "power")
    throw InputError(fmt::format("{}: contact_law@normal = '{}': allowed hertz, power", f.path(), normal));
  law.normal.kind = normal == "hertz" ? NormalLaw::Kind::Hertz : NormalLaw::Kind::PowerLaw;
  law.normal.coefficient = f.double_attribute(g, "normal_coefficient");
  law.normal.exponent = f.double_attribute(g, "normal_exponent");
  law.tangential = tangential_law_from_string(f.string_attribute(g, "tangential"), f.path() + ": contact_law@tangential");
  law.alpha = f.double_attribute(g, "alpha");
  law.friction = f.double_attribute(g, "friction");
  law.damping.beta_n = f.double_attribute(g, "beta_n");
  law.damping.beta_t = f.double_attribute(g, "beta_t");
  law.damping.brilliantov_A = f.double_attribute(g, "brilliantov_A");
  return law;
}

void write_file(const std::string& path, const System& system, const RunRecord& record) {
  Hdf5File f(path, Hdf5File::Mode::Create);
  f.set_attribute("/", "format", std::string(kFormat));
  f.set_attribute("/", "format_version", std::int64_t{kStateFormatVersion});
  f.set_attribute("/", "program_version", std::string(GRANPACK_VERSION));
  f.set_attribute("/", "dim", std::int64_t{system.dim()});
  f.set_attribute("/", "step", static_cast<std::int64_t>(system.step));
  f.set_attribute("/", "time", system.time);
  f.set_attribute("/", "time_step", record.time_step);
  f.set_attribute("/", "neighbor_builds", static_cast<std::int64_t>(system.neighbor_builds()));
  f.set_attribute("/", "skin", system.neighbors().skin());
  f.set_attribute("/", "rng", record.rng);
  f.set_attribute("/", "config", record.config);
  f.set_attribute("/", "protocol", record.protocol);

  f.create_group("/material");
  f.set_attribute("/material", "shear_modulus", record.material.shear_modulus);
  f.set_attribute("/material", "poisson", record.material.poisson);
  f.set_attribute("/material", "density", record.material.density);
  write_law(f, system.law());

  f.create_group("/cell");
  f.write("/cell/H", matrix_rows(system.cell().matrix()), 3);
  f.write("/cell/reference_H", matrix_rows(system.neighbors().reference_matrix()), 3);

  const Particles& p = system.particles();
  f.create_group("/particles");
  f.write("/particles/id", std::vector<std::int64_t>(p.id.begin(), p.id.end()));
  f.write("/particles/radius", p.radius);
  f.write("/particles/mass", p.mass);
  f.write("/particles/inertia", p.inertia);
  f.write("/particles/position", flatten(p.position), 3);
  f.write("/particles/velocity", flatten(p.velocity), 3);
  f.write("/particles/omega", flatten(p.omega), 3);
  f.write("/particles/force", flatten(p.force), 3);
  f.write("/particles/torque", flatten(p.torque), 3);
  std::vector<Vec3> reference = system.neighbors().reference_reduced();
  if (reference.size() != p.size()) reference.assign(p.size(), Vec3::Zero());  // list never built
  f.write("/particles/reference_reduced", flatten(reference), 3);

  const auto contacts = system.stored_history();
  std::vector<std::int64_t> ci, cj;
  std::vector<Vec3> ft;
  for (const auto& c : contacts) {
    ci.push_back(c.i);
    cj.push_back(c.j);
    ft.push_back(c.ft);
  }
  f.create_group("/contacts");
  f.write("/contacts/i", ci);
  f.write("/contacts/j", cj);
  f.write("/contacts/tangential_force", flatten(ft), 3);
  if (system.law().tangential == TangentialLaw::Microslip) {
    // Appendix A law: per contact e (3), T*, T**, previous F_n, stage.
    std::vector<double> slip;
    std::vector<std::int64_t> stage;
    for (const auto& c : contacts) {
      slip.insert(slip.end(), {c.slip.direction.x(), c.slip.direction.y(), c.slip.direction.z(), c.slip.reversal_unload,
                               c.slip.reversal_reload, c.slip.normal_previous});
      stage.push_back(c.slip.stage);
    }
    f.write("/contacts/microslip", slip, 6);
    f.write("/contacts/microslip_stage", stage);
  }
}

void require_finite(const std::string& path, const std::string& name, const std::vector<double>& v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw InputError(fmt::format("{}: {} holds a non-finite value ({} at flat index {})", path, name, v[k], k));
}

void read_microslip(const Hdf5File& f, const std::string& name, std::vector<System::StoredContact>& contacts) {
  const std::size_t m = contacts.size();
  const auto slip = f.read_doubles("/contacts/microslip", m, 6);
  require_finite(name, "contacts/microslip", slip);
  const auto stage = f.read_integers("/contacts/microslip_stage", m);
  for (std::size_t k = 0; k < m; ++k) {
    if (stage[k] < 0 || stage[k] > MicroslipState::Reloading)
      throw InputError(fmt::format("{}: contacts/microslip_stage[{}] = {}: allowed 0 (loading), 1 (unloading), 2 (reloading)",
                                   name, k, stage[k]));
    const double* v = &slip[6 * k];
    contacts[k].slip = {Vec3(v[0], v[1], v[2]), v[3], v[4], v[5], static_cast<MicroslipState::Stage>(stage[k])};
  }
}

}  // namespace

bool is_hdf5_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  return in.gcount() == 8 && std::string(signature, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

void write_state_file(const std::filesystem::path& path, const System& system, const RunRecord& record) {
  write_atomically(path, [&](const std::string& temporary) { write_file(temporary, system, record); });
}

// read_state_file without the file name on messages from the checks of
// Material, ContactLaw, Cell and System, which do not know the file.
static LoadedState read_state(const std::filesystem::path& path) {
  const Hdf5File f(path.string(), Hdf5File::Mode::Read);
  const std::string name = path.string();
  if (!f.exists("/particles") || f.string_attribute("/", "format") != kFormat)
    throw InputError(fmt::format("{}: not a granpack state file (format attribute '{}' expected)", name, kFormat));
  const std::int64_t version = f.integer_attribute("/", "format_version");
  if (version > kStateFormatVersion) {
    std::string writer = "(unknown)";
    try {
      writer = f.string_attribute("/", "program_version");
    } catch (const InputError&) {  // the version message matters more than this attribute
    }
    throw InputError(fmt::format("{}: @format_version = {} is newer than this program: written by granpack {}, this is granpack "
                                 "{}, which reads format_version {}; use a newer granpack",
                                 name, version, writer, GRANPACK_VERSION, kStateFormatVersion));
  }
  if (version != kStateFormatVersion)
    throw InputError(fmt::format("{}: @format_version = {} is not a granpack state format (this granpack reads {})", name,
                                 version, kStateFormatVersion));
  const std::int64_t dim = f.integer_attribute("/", "dim");
  if (dim != 2 && dim != 3) throw InputError(fmt::format("{}: dim = {}: allowed 2 or 3", name, dim));

  RunRecord record;
  record.material.shear_modulus = f.double_attribute("/material", "shear_modulus");
  record.material.poisson = f.double_attribute("/material", "poisson");
  record.material.density = f.double_attribute("/material", "density");
  record.material.validate();
  record.time_step = f.double_attribute("/", "time_step");
  record.rng = f.string_attribute("/", "rng");
  record.config = f.string_attribute("/", "config");
  record.protocol = f.string_attribute("/", "protocol");

  const std::size_t n = f.rows("/particles/radius");
  if (n == 0) throw InputError(fmt::format("{}: /particles/radius is empty: need at least one grain", name));
  require_memory(fmt::format("{}: /particles/radius holds {} grains", name, n),
                 system_memory(static_cast<double>(n), static_cast<int>(dim)));
  Particles p;
  p.resize(n);
  const auto ids = f.read_integers("/particles/id", n);
  p.id.assign(ids.begin(), ids.end());
  p.radius = f.read_doubles("/particles/radius", n);
  p.mass = f.read_doubles("/particles/mass", n);
  p.inertia = f.read_doubles("/particles/inertia", n);
  const char* vectors[] = {"position", "velocity", "omega", "force", "torque", "reference_reduced"};
  std::vector<std::vector<double>> flat;
  for (const char* v : vectors) {
    flat.push_back(f.read_doubles(fmt::format("/particles/{}", v), n, 3));
    require_finite(name, fmt::format("/particles/{}", v), flat.back());
  }
  p.position = unflatten(flat[0]);
  p.velocity = unflatten(flat[1]);
  p.omega = unflatten(flat[2]);
  p.force = unflatten(flat[3]);
  p.torque = unflatten(flat[4]);

  const auto H = f.read_doubles("/cell/H", 3, 3);
  const auto H0 = f.read_doubles("/cell/reference_H", 3, 3);
  for (const auto& [dataset, matrix] : {std::pair{"/cell/H", &H}, std::pair{"/cell/reference_H", &H0}})
    if (const std::string problem = cell_problem(static_cast<int>(dim), matrix_from_rows(*matrix)); !problem.empty())
      throw InputError(fmt::format("{}: {}: {}", name, dataset, problem));
  const Cell cell(static_cast<int>(dim), matrix_from_rows(H));
  std::unordered_set<Index> ids_seen;
  for (std::size_t i = 0; i < n; ++i) {
    if (!ids_seen.insert(p.id[i]).second)
      throw InputError(fmt::format("{}: /particles/id[{}] = {}: duplicate grain id", name, i, p.id[i]));
    if (const std::string problem = grain_problem(cell, p.radius[i], p.position[i]); !problem.empty())
      throw InputError(fmt::format("{}: grain {} (id {}): {} (/particles/radius, /particles/position)", name, i, p.id[i], problem));
    if (!(p.mass[i] > 0.0) || !(p.inertia[i] > 0.0) || !std::isfinite(p.mass[i]) || !std::isfinite(p.inertia[i]))
      throw InputError(fmt::format("{}: grain {} (id {}) has mass {} and inertia {}: both must be finite and > 0 "
                                   "(/particles/mass, /particles/inertia)",
                                   name, i, p.id[i], p.mass[i], p.inertia[i]));
  }
  for (const char* key : {"step", "neighbor_builds"})
    if (const std::int64_t v = f.integer_attribute("/", key); v < 0)
      throw InputError(fmt::format("{}: @{} = {}: must be >= 0", name, key, v));
  for (const char* key : {"time", "time_step"})
    if (const double v = f.double_attribute("/", key); !(v >= 0.0) || !std::isfinite(v))
      throw InputError(fmt::format("{}: @{} = {}: must be a finite number >= 0 [s]", name, key, v));
  const double skin = f.double_attribute("/", "skin");
  System system(cell, std::move(p), read_law(f), skin);
  system.step = static_cast<std::uint64_t>(f.integer_attribute("/", "step"));
  system.time = f.double_attribute("/", "time");
  const auto builds = static_cast<std::uint64_t>(f.integer_attribute("/", "neighbor_builds"));
  if (builds > 0) system.restore_neighbors(matrix_from_rows(H0), unflatten(flat[5]), builds);

  const std::size_t m = f.rows("/contacts/i");
  const auto ci = f.read_integers("/contacts/i", m);
  const auto cj = f.read_integers("/contacts/j", m);
  const auto ft = f.read_doubles("/contacts/tangential_force", m, 3);
  require_finite(name, "contacts/tangential_force", ft);
  std::vector<System::StoredContact> contacts(m);
  for (std::size_t k = 0; k < m; ++k) {
    if (ci[k] < 0 || cj[k] < 0 || ci[k] >= static_cast<std::int64_t>(n) || cj[k] >= static_cast<std::int64_t>(n))
      throw InputError(fmt::format("{}: contact {} refers to grain ({}, {}) of {}", name, k, ci[k], cj[k], n));
    contacts[k] = {static_cast<std::uint32_t>(ci[k]), static_cast<std::uint32_t>(cj[k]), Vec3(ft[3 * k], ft[3 * k + 1], ft[3 * k + 2])};
  }
  if (system.law().tangential == TangentialLaw::Microslip) read_microslip(f, name, contacts);
  if (builds == 0 && m > 0) throw InputError(fmt::format("{}: contacts stored without a neighbour list", name));
  if (builds == 0) return LoadedState{std::move(system), std::move(record)};
  if (const std::size_t lost = system.restore_history(contacts); lost > 0)
    throw InputError(fmt::format("{}: {} stored contacts are not pairs of the neighbour list (corrupt file)", name, lost));
  return LoadedState{std::move(system), std::move(record)};
}

LoadedState read_state_file(const std::filesystem::path& path) {
  require_packing_file(path);
  if (!is_hdf5_file(path))
    throw InputError(fmt::format("{}: not a granpack state file (packing.h5); `granpack convert --in {} --out packing.h5` "
                                 "(in Python granpack.read(path).write('packing.h5')) makes one from a LAMMPS dump or data file",
                                 path.string(), path.string()));
  try {
    return read_state(path);
  } catch (const InputError& e) {
    throw InputError(in_file(path.string(), e.what()));
  }
}

}  // namespace granpack::io

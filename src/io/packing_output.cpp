#include "io/packing_output.h"

#include <fmt/format.h>

#include "core/error.h"
#include "io/lammps_data.h"
#include "io/lammps_dump.h"

namespace granpack::io {

namespace {

enum class Format { State, Dump, Data, Vtk };

Format format_of(const std::filesystem::path& path, const std::string& option) {
  const std::string ext = path.extension().string();
  if (ext == ".h5") return Format::State;
  if (ext == ".dump" || ext == ".lammpstrj") return Format::Dump;
  if (is_lammps_data_path(path)) return Format::Data;
  if (ext == ".vtk") return Format::Vtk;
  throw InputError(fmt::format("{} {}: unknown extension '{}'; allowed .h5 (granpack state), .dump or .lammpstrj "
                               "(LAMMPS dump), .data or .lmp (LAMMPS data file), .vtk (ParaView points)",
                               option, path.string(), ext));
}

}  // namespace

void write_packing(const std::filesystem::path& path, const System& system, const RunRecord& record, const std::string& option) {
  const Format format = format_of(path, option);
  const std::filesystem::path parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    throw InputError(fmt::format("{} {}: directory {} does not exist", option, path.string(), parent.string()));
  switch (format) {
    case Format::State: write_state_file(path, system, record); break;
    case Format::Dump: write_lammps_dump(path, system.cell(), system.particles(), static_cast<std::int64_t>(system.step)); break;
    case Format::Data: write_lammps_data(path, system.cell(), system.particles()); break;
    case Format::Vtk: write_vtk_points(path, system.cell(), system.particles()); break;
  }
}

}  // namespace granpack::io

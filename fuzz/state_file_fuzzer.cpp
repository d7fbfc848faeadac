// libFuzzer target: packing.h5, structure-aware. Random bytes almost never
// get past HDF5's own superblock checks (and HDF5 is not our code), so the
// input is read as a list of edits to a valid state file of 12 grains with
// a neighbour list and contact history: delete an attribute, dataset or
// group; give an attribute a value of any type; overwrite an element of a
// dataset (NaN, inf, negative, huge, raw bits); replace a dataset by one of
// another shape or type. The edited file then goes through
// io::read_state_file and, if accepted, one force evaluation. InputError is
// the expected rejection; any other exception, a crash, a leak or a hang is
// a bug. (state_file_raw_fuzzer feeds raw bytes, for completeness.)
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <vector>

#include "core/error.h"
#include "core/random_gas.h"
#include "dynamics/integrator.h"
#include "fuzz_input_file.h"
#include "io/state_file.h"

namespace {

using namespace granpack;

struct Attribute {
  const char* object;
  const char* key;
};
constexpr Attribute kAttributes[] = {
    {"/", "format"}, {"/", "format_version"}, {"/", "program_version"}, {"/", "dim"}, {"/", "step"}, {"/", "time"},
    {"/", "time_step"}, {"/", "neighbor_builds"}, {"/", "skin"}, {"/", "rng"}, {"/", "config"}, {"/", "protocol"},
    {"/material", "shear_modulus"}, {"/material", "poisson"}, {"/material", "density"}, {"/contact_law", "k_n"},
    {"/contact_law", "k_t"}, {"/contact_law", "normal"}, {"/contact_law", "normal_coefficient"},
    {"/contact_law", "normal_exponent"}, {"/contact_law", "tangential"}, {"/contact_law", "alpha"},
    {"/contact_law", "friction"}, {"/contact_law", "beta_n"}, {"/contact_law", "beta_t"}, {"/contact_law", "brilliantov_A"}};
constexpr const char* kDatasets[] = {
    "/cell/H", "/cell/reference_H", "/particles/id", "/particles/radius", "/particles/mass", "/particles/inertia",
    "/particles/position", "/particles/velocity", "/particles/omega", "/particles/force", "/particles/torque",
    "/particles/reference_reduced", "/contacts/i", "/contacts/j", "/contacts/tangential_force"};
constexpr const char* kGroups[] = {"/material", "/contact_law", "/cell", "/particles", "/contacts"};

template <class T, std::size_t N>
const T& pick(FuzzedDataProvider& in, const T (&items)[N]) {
  return items[in.ConsumeIntegralInRange<std::size_t>(0, N - 1)];
}

double any_double(FuzzedDataProvider& in) {
  constexpr double special[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), 0.0, -0.0, -1.0, 1.0, 2.0, 3.0, 1e308,
                                std::numeric_limits<double>::denorm_min(), 1e-4, 0.5, 1.5};
  if (in.ConsumeBool()) return pick(in, special);
  return in.ConsumeFloatingPoint<double>();
}

std::int64_t any_integer(FuzzedDataProvider& in) {
  constexpr std::int64_t special[] = {0, 1, 2, 3, 4, -1, 11, 12, std::numeric_limits<std::int64_t>::max(),
                                      std::numeric_limits<std::int64_t>::min(), 1 << 30};
  if (in.ConsumeBool()) return pick(in, special);
  return in.ConsumeIntegral<std::int64_t>();
}

void set_attribute(hid_t file, const Attribute& a, FuzzedDataProvider& in) {
  H5Adelete_by_name(file, a.object, a.key, H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  const int kind = in.ConsumeIntegralInRange(0, 2);
  const std::string text = kind == 2 ? in.ConsumeRandomLengthString(64) : std::string();
  const double d = kind == 0 ? any_double(in) : 0.0;
  const std::int64_t i = kind == 1 ? any_integer(in) : 0;
  hid_t type = kind == 0 ? H5Tcopy(H5T_NATIVE_DOUBLE) : kind == 1 ? H5Tcopy(H5T_NATIVE_INT64) : H5Tcopy(H5T_C_S1);
  if (kind == 2) H5Tset_size(type, text.empty() ? 1 : text.size());
  const hid_t attr = H5Acreate_by_name(file, a.object, a.key, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const char nul = '\0';
  const void* value = kind == 0 ? static_cast<const void*>(&d) : kind == 1 ? static_cast<const void*>(&i)
                                                                             : (text.empty() ? &nul : text.data());
  if (attr >= 0) H5Awrite(attr, type, value), H5Aclose(attr);
  H5Tclose(type);
  H5Sclose(space);
}

void set_element(hid_t file, const char* name, FuzzedDataProvider& in) {
  const hid_t set = H5Dopen2(file, name, H5P_DEFAULT);
  if (set < 0) return;
  const hid_t space = H5Dget_space(set);
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  if (count > 0) {
    const hsize_t k = in.ConsumeIntegralInRange<hsize_t>(0, static_cast<hsize_t>(count) - 1);
    const hid_t type = H5Dget_type(set);
    const bool integer = H5Tget_class(type) == H5T_INTEGER;
    H5Tclose(type);
    const double d = integer ? 0.0 : any_double(in);
    const std::int64_t i = integer ? any_integer(in) : 0;
    const hsize_t one = 1;
    const hid_t memory = H5Screate_simple(1, &one, nullptr);
    const hid_t flat = H5Screate_simple(1, reinterpret_cast<const hsize_t*>(&count), nullptr);
    // Select element k of the dataset in row-major order.
    hsize_t dims[2] = {1, 1};
    const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
    hsize_t at[2] = {rank == 2 ? k / dims[1] : k, rank == 2 ? k % dims[1] : 0};
    H5Sselect_elements(space, H5S_SELECT_SET, 1, at);
    H5Dwrite(set, integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT,
             integer ? static_cast<const void*>(&i) : static_cast<const void*>(&d));
    H5Sclose(flat);
    H5Sclose(memory);
  }
  H5Sclose(space);
  H5Dclose(set);
}

void replace_dataset(hid_t file, const char* name, FuzzedDataProvider& in) {
  H5Ldelete(file, name, H5P_DEFAULT);
  const hsize_t dims[2] = {in.ConsumeIntegralInRange<hsize_t>(0, 40), in.ConsumeIntegralInRange<hsize_t>(1, 4)};
  const int rank = in.ConsumeIntegralInRange(1, 2);
  const bool integer = in.ConsumeBool();
  const std::size_t count = dims[0] * (rank == 2 ? dims[1] : 1);
  std::vector<double> d(count);
  std::vector<std::int64_t> i(count);
  for (std::size_t k = 0; k < count; ++k) {
    if (integer)
      i[k] = any_integer(in);
    else
      d[k] = any_double(in);
  }
  const hid_t space = H5Screate_simple(rank, dims, nullptr);
  const hid_t type = integer ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE;
  const hid_t set = H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set >= 0) {
    if (count > 0)
      H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, integer ? static_cast<const void*>(i.data()) : d.data());
    H5Dclose(set);
  }
  H5Sclose(space);
}

void edit(hid_t file, FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 5)) {
    case 0: {
      const Attribute& a = pick(in, kAttributes);
      H5Adelete_by_name(file, a.object, a.key, H5P_DEFAULT);
      break;
    }
    case 1: H5Ldelete(file, pick(in, kDatasets), H5P_DEFAULT); break;
    case 2: H5Ldelete(file, pick(in, kGroups), H5P_DEFAULT); break;
    case 3: set_attribute(file, pick(in, kAttributes), in); break;
    case 4: set_element(file, pick(in, kDatasets), in); break;
    default: replace_dataset(file, pick(in, kDatasets), in); break;
  }
}

// A valid state: 12 overlapping grains with a built list and history.
std::string base_file() {
  GasSpec spec;
  spec.n = 12;
  spec.packing_fraction = 0.55;
  Random rng(7);
  Gas gas = random_gas(spec, Material{}, rng);
  const double skin = 0.1 * gas.particles.min_radius();
  System system(gas.cell, std::move(gas.particles), ContactLaw::from_material(Material{}), skin);
  system.rebuild_neighbors();
  StepIncrement step;
  step.dt = 1e-9;
  for (auto& v : system.particles().velocity) v = Vec3(0.1, -0.2, 0.05);
  system.compute_forces(step);  // tangential springs accumulate: a stored history
  const std::string path = "/tmp/granpack-fuzz-base-" + std::to_string(getpid()) + ".h5";
  io::write_state_file(path, system, io::RunRecord{});
  std::ifstream f(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), {});
  std::remove(path.c_str());
  return bytes;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string base = base_file();
  static granpack::fuzz::InputFile file("packing.h5");
  const std::string& path = file.hold(reinterpret_cast<const std::uint8_t*>(base.data()), base.size());
  FuzzedDataProvider in(data, size);
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t h5 = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (h5 < 0) std::abort();
    for (int edits = in.ConsumeIntegralInRange(0, 6); edits > 0 && in.remaining_bytes() > 0; --edits) edit(h5, in);
    H5Fclose(h5);
  }
  try {
    io::LoadedState state = io::read_state_file(path);
    state.system.compute_forces(StepIncrement{});
  } catch (const InputError&) {
  }
  return 0;
}

#include "io/hdf5_file.h"

#include <fmt/format.h>

#include <limits>

#include "core/error.h"

namespace granpack::io {

namespace {

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integers";
    case H5T_FLOAT: return "floating-point numbers";
    case H5T_STRING: return "strings";
    default: return "a non-numeric type";
  }
}

// Closes an HDF5 identifier with the matching H5?close when it leaves scope.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() {
    if (id_ >= 0) closer_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

}  // namespace

Hdf5File::Hdf5File(const std::string& path, Mode mode) : path_(path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (mode == Mode::Read) {
    if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(fmt::format("{}: missing, unreadable or not an HDF5 file", path));
    file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  } else {
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  }
  if (file_ < 0)
    throw InputError(fmt::format("{}: cannot {} HDF5 file{}", path, mode == Mode::Read ? "open" : "create",
                                 mode == Mode::Read ? " (truncated or corrupt?)" : ""));
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::fail(const std::string& what) const { throw InputError(fmt::format("{}: {}", path_, what)); }

bool Hdf5File::exists(const std::string& object) const {
  if (object == "/") return true;
  return H5Lexists(file_, object.c_str(), H5P_DEFAULT) > 0;
}

void Hdf5File::create_group(const std::string& name) {
  Handle g(H5Gcreate2(file_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) fail("cannot create group " + name);
}

void Hdf5File::write_raw(const std::string& name, hid_t type, const void* data, std::size_t size, std::size_t columns) {
  if (columns == 0 || size % columns != 0) fail(fmt::format("dataset {}: {} values do not fill {} columns", name, size, columns));
  const hsize_t dims[2] = {size / columns, columns};
  Handle space(H5Screate_simple(columns == 1 ? 1 : 2, dims, nullptr), H5Sclose);
  Handle set(H5Dcreate2(file_, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail("cannot create dataset " + name);
  if (size > 0 && H5Dwrite(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot write dataset " + name);
}

void Hdf5File::write(const std::string& name, const std::vector<double>& data, std::size_t columns) {
  write_raw(name, H5T_NATIVE_DOUBLE, data.data(), data.size(), columns);
}

void Hdf5File::write(const std::string& name, const std::vector<std::int64_t>& data, std::size_t columns) {
  write_raw(name, H5T_NATIVE_INT64, data.data(), data.size(), columns);
}

std::size_t Hdf5File::rows(const std::string& name) const {
  if (!exists(name)) fail("missing dataset " + name);
  Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail("cannot open dataset " + name);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 1) fail("dataset " + name + " has no extent");
  return dims[0];
}

void Hdf5File::read_raw(const std::string& name, hid_t type, void* data, std::size_t rows, std::size_t columns) const {
  if (!exists(name)) fail("missing dataset " + name);
  Handle set(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!set.valid()) fail("cannot open dataset " + name);
  Handle space(H5Dget_space(set.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  hsize_t dims[2] = {0, 1};
  if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space.get(), dims, nullptr) != rank)
    fail("dataset " + name + " has an unexpected rank");
  if (dims[0] != rows || dims[1] != columns)
    fail(fmt::format("dataset {} has shape {}x{}, expected {}x{}", name, dims[0], dims[1], rows, columns));
  Handle stored(H5Dget_type(set.get()), H5Tclose);
  const H5T_class_t c = H5Tget_class(stored.get());
  const bool want_integer = H5Tget_class(type) == H5T_INTEGER;
  if (want_integer ? c != H5T_INTEGER : (c != H5T_FLOAT && c != H5T_INTEGER))
    fail(fmt::format("dataset {} holds {}, expected {}", name, class_name(c), want_integer ? "integers" : "numbers"));
  if (rows * columns > 0 && H5Dread(set.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    fail("cannot read dataset " + name + " (truncated file?)");
}

std::vector<double> Hdf5File::read_doubles(const std::string& name, std::size_t rows, std::size_t columns) const {
  std::vector<double> out(rows * columns);
  read_raw(name, H5T_NATIVE_DOUBLE, out.data(), rows, columns);
  return out;
}

std::vector<std::int64_t> Hdf5File::read_integers(const std::string& name, std::size_t rows, std::size_t columns) const {
  std::vector<std::int64_t> out(rows * columns);
  read_raw(name, H5T_NATIVE_INT64, out.data(), rows, columns);
  return out;
}

void Hdf5File::write_attribute(const std::string& object, const std::string& key, hid_t type, const void* value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(H5Acreate_by_name(file_, object.c_str(), key.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
  if (!attr.valid() || H5Awrite(attr.get(), type, value) < 0) fail("cannot write attribute " + object + "@" + key);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& key, double value) {
  write_attribute(object, key, H5T_NATIVE_DOUBLE, &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& key, std::int64_t value) {
  write_attribute(object, key, H5T_NATIVE_INT64, &value);
}

void Hdf5File::set_attribute(const std::string& object, const std::string& key, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), value.empty() ? 1 : value.size());
  H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attr(
      H5Acreate_by_name(file_, object.c_str(), key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  const char empty = '\0';
  if (!attr.valid() || H5Awrite(attr.get(), type.get(), value.empty() ? &empty : value.data()) < 0)
    fail("cannot write attribute " + object + "@" + key);
}

hid_t Hdf5File::open_attribute(const std::string& object, const std::string& key) const {
  if (!exists(object) || H5Aexists_by_name(file_, object.c_str(), key.c_str(), H5P_DEFAULT) <= 0)
    fail("missing attribute " + object + "@" + key);
  const hid_t attr = H5Aopen_by_name(file_, object.c_str(), key.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  if (attr < 0) fail("cannot open attribute " + object + "@" + key);
  return attr;
}

void Hdf5File::require_scalar(hid_t attr, const std::string& object, const std::string& key, bool integer) const {
  Handle space(H5Aget_space(attr), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1) fail("attribute " + object + "@" + key + " is not a single value");
  Handle type(H5Aget_type(attr), H5Tclose);
  const H5T_class_t c = H5Tget_class(type.get());
  if (integer ? c != H5T_INTEGER : (c != H5T_FLOAT && c != H5T_INTEGER))
    fail(fmt::format("attribute {}@{} holds {}, expected {}", object, key, class_name(c), integer ? "an integer" : "a number"));
}

double Hdf5File::double_attribute(const std::string& object, const std::string& key) const {
  Handle attr(open_attribute(object, key), H5Aclose);
  require_scalar(attr.get(), object, key, false);
  double value = std::numeric_limits<double>::quiet_NaN();
  if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) fail("cannot read attribute " + object + "@" + key);
  return value;
}

std::int64_t Hdf5File::integer_attribute(const std::string& object, const std::string& key) const {
  Handle attr(open_attribute(object, key), H5Aclose);
  require_scalar(attr.get(), object, key, true);
  std::int64_t value = 0;
  if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0) fail("cannot read attribute " + object + "@" + key);
  return value;
}

std::string Hdf5File::string_attribute(const std::string& object, const std::string& key) const {
  Handle attr(open_attribute(object, key), H5Aclose);
  Handle type(H5Aget_type(attr.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) > 0)
    fail("attribute " + object + "@" + key + " is not a fixed-length string");
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attr.get(), type.get(), value.data()) < 0) fail("cannot read attribute " + object + "@" + key);
  value.resize(value.find('\0') == std::string::npos ? value.size() : value.find('\0'));
  return value;
}

}  // namespace granpack::io

// A thin RAII layer over the HDF5 C API (libhdf5-dev) for granpack's state
// files: one file, groups, fixed-size datasets of doubles or integers and
// scalar attributes. HDF5's own error printing is switched off; every
// failure becomes an InputError naming the file and the object, so a
// missing, truncated or foreign file exits with code 2.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace granpack::io {

class Hdf5File {
 public:
  enum class Mode { Read, Create };
  Hdf5File(const std::string& path, Mode mode);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  const std::string& path() const { return path_; }
  bool exists(const std::string& object) const;
  void create_group(const std::string& name);

  // Datasets: `columns` = 1 gives a 1-D dataset, otherwise rows x columns.
  void write(const std::string& name, const std::vector<double>& data, std::size_t columns = 1);
  void write(const std::string& name, const std::vector<std::int64_t>& data, std::size_t columns = 1);
  // Reads a dataset and checks its shape (rows, columns; rows = npos: any).
  std::vector<double> read_doubles(const std::string& name, std::size_t rows, std::size_t columns = 1) const;
  std::vector<std::int64_t> read_integers(const std::string& name, std::size_t rows, std::size_t columns = 1) const;
  std::size_t rows(const std::string& name) const;

  // Scalar attributes on an object ("/" for the file).
  void set_attribute(const std::string& object, const std::string& key, double value);
  void set_attribute(const std::string& object, const std::string& key, std::int64_t value);
  void set_attribute(const std::string& object, const std::string& key, const std::string& value);
  double double_attribute(const std::string& object, const std::string& key) const;
  std::int64_t integer_attribute(const std::string& object, const std::string& key) const;
  std::string string_attribute(const std::string& object, const std::string& key) const;

 private:
  [[noreturn]] void fail(const std::string& what) const;
  hid_t open_attribute(const std::string& object, const std::string& key) const;
  // Fails unless the attribute is one number (an integer if `integer`).
  void require_scalar(hid_t attr, const std::string& object, const std::string& key, bool integer) const;
  void write_raw(const std::string& name, hid_t type, const void* data, std::size_t size, std::size_t columns);
  void read_raw(const std::string& name, hid_t type, void* data, std::size_t rows, std::size_t columns) const;
  void write_attribute(const std::string& object, const std::string& key, hid_t type, const void* value);

  std::string path_;
  hid_t file_ = H5I_INVALID_HID;
};

}  // namespace granpack::io

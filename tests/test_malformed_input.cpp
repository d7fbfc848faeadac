// Malformed input (docs/robustness-input.md): every reader (TOML
// configuration, packing.h5, LAMMPS dump) refuses a bad file with exit 2
// and a message naming the file, the place (line, key, dataset, grain) and
// the problem; a run that needs more memory than the machine has is
// refused up front with the estimate. test_bad_input.cpp holds the first
// cases (negative radius in a dump, unknown key, ...).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdlib>
#include <fstream>
#include <initializer_list>

#include "dynamics/integrator.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "bad_input_support.h"
#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;

struct MalformedInput : ::testing::Test {
  fs::path dir, good_dump, good_h5;
  void SetUp() override {
    const testing::GoodInputs good = testing::write_good_inputs();
    dir = good.dir;
    good_dump = good.dump;
    good_h5 = good.h5;
  }
  void TearDown() override { unsetenv("GRANPACK_MEMORY_LIMIT"); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  }
  std::string read(const fs::path& file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Runs `arguments` and expects exit 2, a message holding every one of
  // `named`, and no --out directory.
  void expect_refused(const std::string& arguments, std::initializer_list<std::string> named) {
    const fs::path out = dir / "out";
    const auto r = testing::run_granpack(arguments + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const auto& n : named) EXPECT_NE(r.output.find(n), std::string::npos) << "message should name '" << n << "': " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a refused run must not leave " << out;
  }
  void expect_config_refused(const std::string& toml, std::initializer_list<std::string> named) {
    const fs::path file = write("model.toml", toml);
    expect_refused("forces --in '" + good_dump.string() + "' --config '" + file.string() + "'", named);
  }
  void expect_dump_refused(const std::string& text, std::initializer_list<std::string> named, int dim = 3) {
    const fs::path file = write("bad.dump", text);
    expect_refused("forces --dim " + std::to_string(dim) + " --in '" + file.string() + "'", named);
  }
  // A copy of the good state file with `edit` applied through the HDF5 C API.
  template <class Edit>
  fs::path edited_h5(Edit edit) {
    const fs::path file = dir / "bad.h5";
    fs::copy_file(good_h5, file, fs::copy_options::overwrite_existing);
    const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    EXPECT_GE(h5, 0);
    edit(h5);
    H5Fclose(h5);
    return file;
  }
  std::string forces_on(const fs::path& file) { return "forces --in '" + file.string() + "'"; }
};

// Overwrites element `k` of a double dataset.
void set_double(hid_t h5, const char* dataset, hsize_t k, double value) {
  const hid_t set = H5Dopen2(h5, dataset, H5P_DEFAULT);
  const hid_t space = H5Dget_space(set);
  hsize_t dims[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  const hsize_t at[2] = {rank == 2 ? k / dims[1] : k, rank == 2 ? k % dims[1] : 0};
  H5Sselect_elements(space, H5S_SELECT_SET, 1, at);
  const hsize_t one = 1;
  const hid_t memory = H5Screate_simple(1, &one, nullptr);
  ASSERT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, &value), 0);
  H5Sclose(memory);
  H5Sclose(space);
  H5Dclose(set);
}

void replace_attribute(hid_t h5, const char* object, const char* key, hid_t type, const void* value) {
  H5Adelete_by_name(h5, object, key, H5P_DEFAULT);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate_by_name(h5, object, key, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Awrite(attr, type, value), 0);
  H5Aclose(attr);
  H5Sclose(space);
}

// --- TOML configuration -------------------------------------------------

TEST_F(MalformedInput, ConfigTruncated) {
  expect_config_refused("[material]\nshear_modulus = 29e9\n[cont", {"model.toml:3:"});
}

TEST_F(MalformedInput, ConfigWrongType) {
  expect_config_refused("[material]\npoisson = 0.2\ndensity = \"heavy\"\n",
                        {"model.toml:3:", "material.density", "must be a number, not a string"});
}

TEST_F(MalformedInput, ConfigNaN) {
  expect_config_refused("[material]\nshear_modulus = nan\n", {"model.toml:2:", "material.shear_modulus", "finite"});
}

TEST_F(MalformedInput, ConfigRadiusNotPositive) {
  expect_config_refused("[grains]\nr1 = -1e-4\n", {"model.toml", "grains.r1 = -0.0001", "must be a radius > 0"});
  expect_config_refused("[grains]\nr2 = 0\n", {"model.toml", "grains.r2 = 0", "must be a radius > 0"});
}

TEST_F(MalformedInput, ConfigUnknownKeyHasItsLine) {
  expect_config_refused("[contact]\nalpha = 1\nfriction_coeff = 0.3\n", {"model.toml:3:", "contact.friction_coeff"});
}

// --- packing.h5 -----------------------------------------------------------

TEST_F(MalformedInput, StateFileTruncated) {
  const std::string bytes = read(good_h5);
  const fs::path cut = write("cut.h5", bytes.substr(0, bytes.size() - 64));
  expect_refused(forces_on(cut), {"cut.h5", "truncated"});
}

TEST_F(MalformedInput, StateFileWrongTypes) {
  const fs::path file = edited_h5([](hid_t h5) {
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, 5);
    replace_attribute(h5, "/", "dim", text, "three");
    H5Tclose(text);
  });
  expect_refused(forces_on(file), {"bad.h5", "/@dim", "holds strings, expected an integer"});
  const fs::path ids = edited_h5([](hid_t h5) {
    H5Ldelete(h5, "/particles/id", H5P_DEFAULT);
    const hsize_t n = 50;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t set = H5Dcreate2(h5, "/particles/id", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dclose(set);
    H5Sclose(space);
  });
  expect_refused(forces_on(ids), {"bad.h5", "/particles/id", "holds floating-point numbers, expected integers"});
}

TEST_F(MalformedInput, StateFileNaNCoordinate) {
  const fs::path file = edited_h5([](hid_t h5) { set_double(h5, "/particles/position", 7, std::nan("")); });
  expect_refused(forces_on(file), {"bad.h5", "position", "non-finite", "flat index 7"});
}

TEST_F(MalformedInput, StateFileRadiusNotPositive) {
  for (double r : {0.0, -1e-4}) {
    const fs::path file = edited_h5([&](hid_t h5) { set_double(h5, "/particles/radius", 3, r); });
    expect_refused(forces_on(file), {"bad.h5", "grain 3 (id", "radius", "must be a finite number > 0", "/particles/radius"});
  }
}

TEST_F(MalformedInput, StateFileGrainOutsideCell) {
  const fs::path file = edited_h5([](hid_t h5) { set_double(h5, "/particles/position", 3 * 5 + 1, 1.0); });  // 1 m: far outside
  expect_refused(forces_on(file), {"bad.h5", "grain 5 (id", "lies outside the cell", "reduced coordinate 1"});
}

TEST_F(MalformedInput, StateFileDuplicateIds) {
  const fs::path file = edited_h5([](hid_t h5) {
    const hid_t set = H5Dopen2(h5, "/particles/id", H5P_DEFAULT);
    std::vector<std::int64_t> id(50);
    H5Dread(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, id.data());
    id[9] = id[2];
    H5Dwrite(set, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, id.data());
    H5Dclose(set);
  });
  expect_refused(forces_on(file), {"bad.h5", "/particles/id[9]", "duplicate grain id"});
}

TEST_F(MalformedInput, StateFileNewerVersion) {
  const fs::path file = edited_h5([](hid_t h5) {
    const std::int64_t v = io::kStateFormatVersion + 1;
    replace_attribute(h5, "/", "format_version", H5T_NATIVE_INT64, &v);
  });
  expect_refused(forces_on(file), {"bad.h5", "@format_version = " + std::to_string(io::kStateFormatVersion + 1),
                                   "newer than this program", "use a newer granpack"});
}

TEST_F(MalformedInput, StateFileDegenerateCell) {
  const fs::path file = edited_h5([](hid_t h5) { set_double(h5, "/cell/H", 3, -1e300); });  // H(1, 0): found by fuzzing
  expect_refused(forces_on(file), {"bad.h5", "/cell/H", "degenerate"});
  const fs::path huge = edited_h5([](hid_t h5) {  // finite entries, infinite volume: found by fuzzing
    for (hsize_t k : {0, 4, 8}) set_double(h5, "/cell/reference_H", k, 2e295);
  });
  expect_refused(forces_on(huge), {"bad.h5", "/cell/reference_H", "volume inf", "must be finite"});
}

TEST_F(MalformedInput, StateFileInvalidLawNamesTheFile) {
  const fs::path file = edited_h5([](hid_t h5) {
    const double a = 2.0;
    replace_attribute(h5, "/contact_law", "alpha", H5T_NATIVE_DOUBLE, &a);
  });
  expect_refused(forces_on(file), {"bad.h5: ", "alpha = 2", "[0, 1]"});
}

// --- LAMMPS dump ----------------------------------------------------------

std::string dump(const std::string& atoms, const std::string& columns = "id x y z radius", int n = 2) {
  return "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n" + std::to_string(n) +
         "\nITEM: BOX BOUNDS pp pp pp\n0 1e-3\n0 1e-3\n0 1e-3\nITEM: ATOMS " + columns + "\n" + atoms;
}

TEST_F(MalformedInput, DumpTruncated) {
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 5e-4 5e-4 5e-4 1e-4\n", "id x y z radius", 40),
                      {"bad.dump:9", "number of atoms = 40", "truncated"});
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 5e-4 5e-4 5e-4 1e-4\n3 5e-4 5e-4 5e-4\n", "id x y z radius", 4),
                      {"bad.dump:12", "atom 3 of 4"});
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n", "id x y z radius", 2), {"bad.dump", "ends at line 10", "truncated"});
}

TEST_F(MalformedInput, DumpWrongType) {
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 5e-4 abc 5e-4 1e-4\n"), {"bad.dump:11", "column 'y'", "'abc' is not a number"});
  expect_dump_refused(dump("1.5 1e-4 1e-4 1e-4 1e-4\n2 5e-4 5e-4 5e-4 1e-4\n"), {"bad.dump:10", "id 1.5 is not an integer"});
}

TEST_F(MalformedInput, DumpNaNCoordinate) {
  expect_dump_refused(dump("1 1e-4 1e-4 nan 1e-4\n2 5e-4 5e-4 5e-4 1e-4\n"), {"bad.dump:10", "column 'z'", "not a finite number"});
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 1e999 5e-4 5e-4 1e-4\n"), {"bad.dump:11", "column 'x'", "not a finite number"});
}

TEST_F(MalformedInput, DumpRadiusNotPositive) {
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 0\n2 5e-4 5e-4 5e-4 1e-4\n"), {"bad.dump:10", "atom id 1", "radius 0 must be"});
}

TEST_F(MalformedInput, DumpGrainOutsideCell) {
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 5e-4 5e-3 5e-4 1e-4\n"),
                      {"bad.dump:11", "atom id 2", "lies outside the cell", "reduced coordinate 1 = 5"});
  expect_dump_refused(dump("1 1e-4 1e-4 0 1e-4\n2 5e-4 5e-4 1e-5 1e-4\n"), {"bad.dump:11", "plane z = 0"}, 2);
}

TEST_F(MalformedInput, DumpDuplicateIds) {
  expect_dump_refused(dump("7 1e-4 1e-4 1e-4 1e-4\n7 5e-4 5e-4 5e-4 1e-4\n"), {"bad.dump:11", "duplicate atom id 7"});
}

TEST_F(MalformedInput, DumpDuplicateColumn) {  // found by fuzzing: read past the end of the atom's values
  expect_dump_refused(dump("1 1e-4 1e-4 1e-4 1e-4\n2 5e-4 5e-4 5e-4 1e-4\n", "id x y z radius radius"),
                      {"bad.dump:9", "column 'radius' appears twice"});
}

TEST_F(MalformedInput, DumpDegenerateBox) {
  expect_dump_refused("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n0 1e300 1e299\n0 1e-3 0\n0 "
                      "1e-3 0\nITEM: ATOMS id x y z radius\n1 1e-4 1e-4 1e-4 1e-4\n",
                      {"bad.dump:8", "box bounds", "degenerate"});
}

// --- LAMMPS data file -----------------------------------------------------

std::string data(const std::string& atoms, const std::string& atoms_keyword = "Atoms # sphere", int n = 2) {
  return "granpack test\n\n" + std::to_string(n) + " atoms\n1 atom types\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n0 1e-3 zlo zhi\n\n" +
         atoms_keyword + "\n\n" + atoms;
}

TEST_F(MalformedInput, DataFileRefusals) {
  auto refused = [&](const std::string& text, std::initializer_list<std::string> named) {
    const fs::path file = write("bad.data", text);
    expect_refused("forces --in '" + file.string() + "'", named);
  };
  const std::string two = "1 1 2e-4 2600 1e-4 1e-4 1e-4\n2 1 2e-4 2600 5e-4 5e-4 5e-4\n";
  refused(data(two, "Atoms # atomic"), {"bad.data:9", "atom_style sphere"});
  refused(data(two, "Atoms", 40), {"bad.data", "40 atoms", "truncated"});
  refused(data("1 1 2e-4 2600 1e-4 1e-4 1e-4\n"), {"bad.data", "ends at line", "Atoms line 2 of 2"});
  refused(data("1 1 2e-4 2600 1e-4 1e-4\n2 1 2e-4 2600 5e-4 5e-4 5e-4\n"), {"bad.data:11", "id type diameter density x y z"});
  refused(data("1 1 2e-4 2600 1e-4 1e-4 1e-4\n1 1 2e-4 2600 5e-4 5e-4 5e-4\n"), {"bad.data:12", "duplicate atom id 1"});
  refused(data("1 1 2e-4 2600 1e-4 1e-4 1e-4\n2 1 2e-4 2500 5e-4 5e-4 5e-4\n"), {"bad.data:12", "density 2500 differs"});
  refused(data("1 1 0 2600 1e-4 1e-4 1e-4\n2 1 2e-4 2600 5e-4 5e-4 5e-4\n"), {"bad.data:11", "atom id 1", "radius 0 must be"});
  refused(data(two + "\nBonds\n\n1 1 1 2\n"), {"bad.data:14", "section 'Bonds'"});
  refused(data(two + "\nVelocities\n\n3 0 0 0 0 0 0\n2 0 0 0 0 0 0\n"), {"bad.data:16", "atom id 3, which Atoms does not have"});
  refused("t\n\n2 atoms\n0 1e-3 xlo xhi\n0 1e-3 ylo yhi\n\nAtoms\n\n" + two, {"bad.data", "no 'zlo zhi' line"});
  refused("t\n\n2 atoms\n3 bonds\n", {"bad.data:4", "'3 bonds'", "not a header line"});
}

// --- resource limits ------------------------------------------------------

TEST_F(MalformedInput, RunsTooLargeForTheMachineAreRefused) {
  for (const std::string command : {"prepare --N 1000000000 --p 1e5", "bench --N 1000000000 --steps 1"})
    expect_refused(command, {"--N 1000000000", "would need about", "grains x", "bytes available ("});
  expect_refused("sweep --N 1000000000 --pressures 1e5 --seeds 1 --jobs 2",
                 {"--N 1000000000 with 1 prepare runs at once", "would need about", "bytes available"});
}

TEST_F(MalformedInput, MemoryLimitFromTheEnvironment) {
  // 64 MB go to the program itself: 65 MB leave 1 MB, too little for 10^4 grains.
  setenv("GRANPACK_MEMORY_LIMIT", "65e6", 1);
  expect_refused("prepare --N 10000 --p 1e5", {"--N 10000", "would need about", "GRANPACK_MEMORY_LIMIT"});
  // 150 kB left: enough to read the 50 grains (estimate about 94 kB), not
  // for the linear response on top: the cheaper of its two solvers,
  // conjugate gradients here (about 320 kB), is what the message names.
  setenv("GRANPACK_MEMORY_LIMIT", "6.415e7", 1);
  expect_refused("moduli --method linear --force --in '" + good_h5.string() + "'",
                 {"conjugate gradients", "GRANPACK_MEMORY_LIMIT"});
  setenv("GRANPACK_MEMORY_LIMIT", "lots", 1);
  expect_refused("prepare --N 100 --p 1e5", {"GRANPACK_MEMORY_LIMIT = 'lots'"});
}

TEST_F(MalformedInput, StateFileClaimingTooManyGrains) {
  // A dataset of 2e9 radii that was never written costs HDF5 nothing; reading it would.
  const fs::path file = edited_h5([](hid_t h5) {
    H5Ldelete(h5, "/particles/radius", H5P_DEFAULT);
    const hsize_t n = 2000000000;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    H5Dclose(H5Dcreate2(h5, "/particles/radius", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
  });
  expect_refused(forces_on(file), {"bad.h5", "/particles/radius holds 2000000000 grains", "would need about"});
}

}  // namespace
}  // namespace granpack

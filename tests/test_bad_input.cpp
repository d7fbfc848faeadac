// Bad input (docs/cli.md "Common to every command"): exit 2, a message that
// names the key or file and what is allowed, and no partial output.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "dynamics/integrator.h"
#include "io/lammps_dump.h"
#include "io/state_file.h"
#include "bad_input_support.h"
#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;

struct BadInput : ::testing::Test {
  fs::path dir;
  fs::path good_dump, good_h5;
  void SetUp() override {
    const testing::GoodInputs good = testing::write_good_inputs();
    dir = good.dir;
    good_dump = good.dump;
    good_h5 = good.h5;
  }
  void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }
  std::string read(const fs::path& file) {
    std::ifstream in(file);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Runs forces on `input` and expects exit 2, a message containing `named`, no --out.
  void expect_refused(const std::string& arguments, const std::string& named) {
    const fs::path out = dir / "out";
    const auto r = testing::run_granpack(arguments + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << "message should name '" << named << "': " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a refused run must not leave " << out;
  }
};

TEST_F(BadInput, GoodInputsAreAccepted) {
  const auto r = testing::run_granpack("forces --in '" + good_dump.string() + "' --out '" + (dir / "a").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto h = testing::run_granpack("forces --in '" + good_h5.string() + "' --out '" + (dir / "b").string() + "'", dir);
  EXPECT_EQ(h.exit_code, 0) << h.output;
  EXPECT_TRUE(fs::exists(dir / "a" / "summary.json"));
}

// A state file carries its own law; --tangential, --alpha and
// --friction-coefficient, where given, change it (they used to be ignored
// for state files, and bench made its packing Hertz-Mindlin whatever
// --tangential said).
TEST_F(BadInput, ModelFlagsChangeTheLawOfAStateFile) {
  const auto law_of = [&](const std::string& flags, const std::string& name) {
    const fs::path out = dir / name;
    const auto r = testing::run_granpack("forces --in '" + good_h5.string() + "' " + flags + " --out '" + out.string() + "'", dir);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(read(out / "summary.json")).at("contact_law").get<std::string>();
  };
  EXPECT_NE(law_of("--tangential off", "off").find("tangential: none"), std::string::npos);
  const std::string on = law_of("--tangential on --friction-coefficient 0.45 --alpha 0.5", "on");
  EXPECT_NE(on.find("Mindlin"), std::string::npos) << on;
  EXPECT_NE(on.find("mu_f = 0.45"), std::string::npos) << on;
  EXPECT_NE(on.find("alpha = 0.5"), std::string::npos) << on;
  const auto bench = testing::run_granpack("bench --N 300 --steps 5 --threads 1 --json --tangential off", dir);
  ASSERT_EQ(bench.exit_code, 0) << bench.output;
  EXPECT_NE(bench.output.find("tangential: none"), std::string::npos) << bench.output;
}

TEST_F(BadInput, NegativeRadiusInDump) {
  std::string text = read(good_dump);
  const auto line = text.find("\n1 1 ");  // atom id 1: "id type radius ..."
  ASSERT_NE(line, std::string::npos);
  write(dir / "bad.dump", text.substr(0, line + 5) + "-" + text.substr(line + 5));
  expect_refused("forces --in '" + (dir / "bad.dump").string() + "'", "radius");
}

TEST_F(BadInput, ZeroGrains) {
  write(dir / "empty.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y z radius\n");
  expect_refused("forces --in '" + (dir / "empty.dump").string() + "'", "at least one grain");
  expect_refused("bench --N 0 --steps 1", "--N 0");
}

TEST_F(BadInput, TruncatedDump) {
  const std::string text = read(good_dump);
  write(dir / "cut.dump", text.substr(0, text.size() / 2));
  expect_refused("forces --in '" + (dir / "cut.dump").string() + "'", "cut.dump");
}

TEST_F(BadInput, MissingAndTruncatedStateFile) {
  expect_refused("forces --in '" + (dir / "missing.h5").string() + "'", "missing.h5");
  const std::string bytes = read(good_h5);
  write(dir / "cut.h5", bytes.substr(0, bytes.size() / 2));
  expect_refused("forces --in '" + (dir / "cut.h5").string() + "'", "cut.h5");
}

TEST_F(BadInput, UnknownKeyInConfig) {
  write(dir / "typo.toml", "[material]\nshear_modulus = 29e9\nshear_modulu = 1.0\n");
  expect_refused("forces --in '" + good_dump.string() + "' --config '" + (dir / "typo.toml").string() + "'",
                 "material.shear_modulu");
}

TEST_F(BadInput, WrongTypeInConfig) {
  write(dir / "type.toml", "[material]\nshear_modulus = \"glass\"\n");
  expect_refused("forces --in '" + good_dump.string() + "' --config '" + (dir / "type.toml").string() + "'",
                 "material.shear_modulus");
}

TEST_F(BadInput, OutOfRangeValues) {
  write(dir / "range.toml", "[material]\npoisson = 0.7\n");
  expect_refused("forces --in '" + good_dump.string() + "' --config '" + (dir / "range.toml").string() + "'", "poisson");
  expect_refused("forces --in '" + good_dump.string() + "' --alpha 2", "alpha");
  expect_refused("forces --in '" + good_dump.string() + "' --threads 0", "--threads 0");
  expect_refused("forces --in '" + good_dump.string() + "' --threads 100000", "thread count from 1 to");
}

TEST_F(BadInput, PrepareRefusesImpossibleRuns) {
  expect_refused("prepare --N 500 --p 0", "--p 0");
  expect_refused("prepare --N 500 --p -1e5", "target pressure must be > 0");
  expect_refused("prepare --N 5 --p 1e5", "too few grains");
  expect_refused("prepare --N 500 --p 1e5 --max-steps 100", "impossible budget");
  expect_refused("prepare --N 500 --p 1e5 --max-steps 0", "--max-steps 0");
  expect_refused("prepare --N 500 --p 1e5 --aspect 4,0,1", "--aspect");
  expect_refused("prepare --N 500 --p 1e5 --max-time -1", "--max-time -1");
  expect_refused("prepare --N 500 --p 1e5 --aspect 4,1", "--aspect");
  expect_refused("prepare --N 500 --p 1e5 --relaxer damped --max-steps 100", "impossible budget");
}

TEST_F(BadInput, UnknownOutputFormat) {
  const auto r = testing::run_granpack("convert --in '" + good_dump.string() + "' --out '" + (dir / "x.xyz").string() + "'", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(".xyz"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "x.xyz"));
}

// A LAMMPS that cannot run the deck: exit 2 with what it said, and the deck kept to look at.
TEST_F(BadInput, SoundSaysWhyLammpsFailed) {
  const std::string data = GRANPACK_TEST_DATA;
  const auto r = testing::run_granpack("sound --in '" + data + "/3d_sound_1MPa/packing.h5' --engine lammps --lammps /bin/false "
                                       "--polarisation longitudinal --no-plots --out '" + (dir / "out").string() + "'",
                                       dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("LAMMPS failed (exit 1)"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "lammps" / "01_longitudinal_1e-07_background_check" / "in.pulse"));
}

TEST_F(BadInput, SoundAndModesRefuseWhatTheyCannotMeasure) {
  const std::string data = GRANPACK_TEST_DATA;
  expect_refused("sound --in '" + good_h5.string() + "'", "not at equilibrium");
  expect_refused("modes --in '" + good_h5.string() + "'", "not at equilibrium");
  expect_refused("sound --in '" + data + "/3d_frictionless/packing.h5'", "sample too short");
  expect_refused("sound --in '" + data + "/3d_frictionless/packing.h5' --strain 0", "--strain 0");
  expect_refused("sound --in '" + data + "/3d_frictionless/packing.h5' --wavelength 1", "--wavelength 1");
  // At 1 MPa the overlaps are about 6e-4 R: a strain of 3e-3 opens contacts.
  expect_refused("sound --in '" + data + "/3d_sound_1MPa/packing.h5' --polarisation longitudinal --strain 3e-3",
                 "outside the linear window");
  // The LAMMPS engine's options, and what it cannot carry (protocol/lammps_pulse.h).
  expect_refused("sound --in '" + data + "/3d_sound_1MPa/packing.h5' --mpi 2", "are for --engine lammps");
  expect_refused("sound --in '" + data + "/3d_sound_1MPa/packing.h5' --engine lammps --lammps /nonexistent/lmp", "not found");
  expect_refused("sound --in '" + data + "/3d_frictional/packing.h5' --engine lammps",
                 "no tangential history");
}

}  // namespace
}  // namespace granpack

namespace granpack {
namespace {

// A 2D packing written as a dump or data file reads back as 2D without
// --dim (every grain at z = 0; granpack's data file says so in its title),
// never silently as a 3D one; --dim still decides where it is given.
TEST(DimensionFromTheFile, TwoDimensionalFilesReadBackAsTwoDimensional) {
  const auto dir = testing::scratch_dir("dimension_from_the_file");
  const std::string packing = std::string(GRANPACK_TEST_DATA) + "/2d_frictionless/packing.h5";
  for (const char* ext : {"dump", "data"}) {
    const auto file = dir / (std::string("c2d.") + ext);
    ASSERT_EQ(testing::run_granpack("convert --in '" + packing + "' --out '" + file.string() + "'", dir).exit_code, 0);
    const auto back = dir / (std::string("back_") + ext + ".h5");
    const auto r = testing::run_granpack("convert --in '" + file.string() + "' --out '" + back.string() + "'", dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const io::LoadedState original = io::read_state_file(packing), read = io::read_state_file(back);
    EXPECT_EQ(read.system.dim(), 2) << ext;
    EXPECT_EQ(read.system.size(), original.system.size()) << ext;
    EXPECT_NEAR(read.system.cell().volume(), original.system.cell().volume(), 1e-12 * original.system.cell().volume()) << ext;
  }
  // A 3D packing stays 3D; a 2D file asked as 3D is read as asked.
  const std::string packing3d = std::string(GRANPACK_TEST_DATA) + "/3d_frictionless/packing.h5";
  ASSERT_EQ(testing::run_granpack("convert --in '" + packing3d + "' --out '" + (dir / "c3d.dump").string() + "'", dir).exit_code, 0);
  ASSERT_EQ(testing::run_granpack("convert --in '" + (dir / "c3d.dump").string() + "' --out '" + (dir / "b3.h5").string() + "'", dir).exit_code, 0);
  EXPECT_EQ(io::read_state_file(dir / "b3.h5").system.dim(), 3);
  ASSERT_EQ(testing::run_granpack("convert --in '" + (dir / "c2d.dump").string() + "' --dim 3 --out '" + (dir / "as3.h5").string() + "'",
                                  dir).exit_code, 0);
  EXPECT_EQ(io::read_state_file(dir / "as3.h5").system.dim(), 3);
}

}  // namespace
}  // namespace granpack

// The files of `granpack analyze` read back: the VTK line files through an
// independent legacy-VTK POLYDATA parser written here (Python's vtk is not
// installed), the LAMMPS dump through io/lammps_dump.h's reader, the LAMMPS
// bond data through its Atoms/Bonds sections.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "core/random.h"
#include "io/force_network_files.h"
#include "io/lammps_dump.h"
#include "test_support.h"

namespace granpack {
namespace {

// A legacy VTK POLYDATA file with POINTS, LINES and CELL_DATA scalars.
struct VtkLines {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> lines;
  std::map<std::string, std::vector<double>> cell_scalars;
};

VtkLines read_vtk_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# vtk DataFile Version", 0), 0u) << line;
  std::getline(in, line);  // title
  std::string word;
  in >> word;
  EXPECT_EQ(word, "ASCII");
  in >> word >> line;
  EXPECT_EQ(word + " " + line, "DATASET POLYDATA");
  VtkLines v;
  std::size_t cells = 0;
  while (in >> word) {
    if (word == "POINTS") {
      std::size_t n;
      in >> n >> word;
      v.points.resize(n);
      for (auto& p : v.points) in >> p.x() >> p.y() >> p.z();
    } else if (word == "LINES") {
      std::size_t n, size;
      in >> n >> size;
      std::size_t read = 0;
      for (std::size_t k = 0; k < n; ++k) {
        int count;
        in >> count;
        std::vector<int> ids(static_cast<std::size_t>(count));
        for (int& id : ids) in >> id;
        read += ids.size() + 1;
        v.lines.push_back(ids);
      }
      EXPECT_EQ(read, size);
    } else if (word == "CELL_DATA") {
      in >> cells;
    } else if (word == "SCALARS") {
      std::string name, type, lookup, table;
      int components;
      in >> name >> type >> components >> lookup >> table;
      EXPECT_EQ(components, 1);
      std::vector<double>& values = v.cell_scalars[name];
      values.resize(cells);
      for (double& x : values) in >> x;
    } else {
      ADD_FAILURE() << "unexpected keyword " << word;
      break;
    }
  }
  EXPECT_FALSE(in.bad());
  return v;
}

TEST(ChainFiles, VtkSegmentsReadBack) {
  Random rng(3);
  std::vector<io::ForceSegment> segments;
  for (int k = 0; k < 7; ++k)
    segments.push_back({Vec3(rng.uniform(0, 1e-3), rng.uniform(0, 1e-3), rng.uniform(0, 1e-3)),
                        Vec3(rng.uniform(0, 1e-3), rng.uniform(0, 1e-3), rng.uniform(0, 1e-3)), rng.uniform(0, 1), k % 3 - 1});
  const auto dir = testing::scratch_dir("chain_files_vtk");
  io::write_vtk_segments(dir / "a.vtk", "test", segments);
  const VtkLines v = read_vtk_lines(dir / "a.vtk");
  ASSERT_EQ(v.lines.size(), segments.size());
  ASSERT_EQ(v.cell_scalars.at("force").size(), segments.size());
  for (std::size_t k = 0; k < segments.size(); ++k) {
    ASSERT_EQ(v.lines[k].size(), 2u);
    // 17 significant digits: the doubles come back exactly.
    EXPECT_EQ(v.points[static_cast<std::size_t>(v.lines[k][0])], segments[k].from);
    EXPECT_EQ(v.points[static_cast<std::size_t>(v.lines[k][1])], segments[k].to);
    EXPECT_EQ(v.cell_scalars.at("force")[k], segments[k].force);
    EXPECT_EQ(v.cell_scalars.at("path")[k], segments[k].path);
  }
  io::write_vtk_segments(dir / "empty.vtk", "none", {});
  EXPECT_TRUE(read_vtk_lines(dir / "empty.vtk").lines.empty());
}

System small_system() {
  System s = testing::gas_system(40, 3, 0.3, 11, ContactLaw::frictionless(Material{}));
  s.rebuild_neighbors();
  return s;
}

TEST(ChainFiles, DumpReReadsIntoTheSameState) {
  const System s = small_system();
  const auto dir = testing::scratch_dir("chain_files_dump");
  io::write_lammps_dump(dir / "chains.dump", s.cell(), s.particles(), 7);
  const io::DumpFrame f = io::read_lammps_dump(dir / "chains.dump", 3);
  EXPECT_EQ(f.timestep, 7);
  ASSERT_EQ(f.particles.size(), s.size());
  EXPECT_LT((f.cell.matrix() - s.cell().matrix()).norm(), 1e-15 * s.cell().matrix().norm());  // cubic: Q = I
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(f.particles.id[i], s.particles().id[i]);
    EXPECT_EQ(f.particles.radius[i], s.particles().radius[i]);
    const Vec3 d = s.cell().minimum_image(f.particles.position[i] - s.particles().position[i]);
    EXPECT_LT(d.norm(), 1e-15 * s.cell().min_perpendicular_width());
  }
}

TEST(ChainFiles, BondDataListsTheBonds) {
  const System s = small_system();
  const std::vector<io::Bond> bonds{{0, 5, 0}, {5, 9, 0}, {3, 4, 1}};
  const auto dir = testing::scratch_dir("chain_files_data");
  io::write_lammps_bond_data(dir / "chains.data", s.cell(), s.particles(), bonds);
  std::ifstream in(dir / "chains.data");
  std::string line;
  std::size_t atoms = 0, nbonds = 0;
  std::map<Index, int> molecule;
  std::vector<std::pair<Index, Index>> read;
  enum { Header, Atoms, Bonds } section = Header;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    if (line.find(" atoms") != std::string::npos && section == Header) w >> atoms;
    if (line.find(" bonds") != std::string::npos && section == Header) w >> nbonds;
    if (line.rfind("Atoms", 0) == 0) section = Atoms;
    if (line.rfind("Bonds", 0) == 0) section = Bonds;
    Index a, b, c, d;
    if (section == Atoms && (w >> a >> b >> c)) molecule[a] = static_cast<int>(b);
    if (section == Bonds && (w >> a >> b >> c >> d)) read.emplace_back(c, d);
  }
  EXPECT_EQ(atoms, s.size());
  EXPECT_EQ(molecule.size(), s.size());
  ASSERT_EQ(nbonds, bonds.size());
  ASSERT_EQ(read.size(), bonds.size());
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    EXPECT_EQ(read[k].first, s.particles().id[bonds[k].i]);
    EXPECT_EQ(read[k].second, s.particles().id[bonds[k].j]);
    EXPECT_EQ(molecule[read[k].first], bonds[k].path + 1);
  }
  EXPECT_EQ(molecule[s.particles().id[1]], 0);  // on no path
}

}  // namespace
}  // namespace granpack

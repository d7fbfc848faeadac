// granpack against Debian's LAMMPS on identical configurations:
// the static forces and stress of `granpack forces` on a LAMMPS dump, and a
// short frictional run. Without LAMMPS the tests fail, naming the package.
// See docs/validation.md for the law mapping and
// for why the dynamic comparison has a tolerance above round-off.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "dynamics/integrator.h"
#include "dynamics/time_step.h"
#include "io/lammps_data.h"
#include "io/lammps_dump.h"
#include "io/packing_input.h"
#include "lammps_runner.h"
#include "measure/packing_measures.h"
#include "protocol/compression.h"
#include "test_support.h"

namespace granpack {
namespace {

using testing::run_lammps;

constexpr double kFriction = 0.3;

// A bidisperse glass packing compressed (frictionless) towards 1 MPa, phi
// about 0.59, Z about 5: overlaps xi/R of 1e-4 to 1e-2, as in dense states.
System compressed_packing(double& dt) {
  System s = testing::dilute_gas_system(400, 3, 7, ContactLaw::frictionless(Material{}));
  dt = paper_time_step(0.1, s.particles().min_radius(), Material{});
  CompressionSettings c;
  c.target_pressure = 1e6;
  c.time_step = dt;
  c.max_strain_per_step = 2e-5;
  c.damping.translational = c.damping.rotational = 0.01 / dt;
  c.max_steps = 30000;  // not to equilibrium: a loaded, overlapping packing is all the comparison needs
  EXPECT_GT(compress_to_pressure(s, c).pressure, 1e5);
  return s;
}

std::map<long, std::pair<Vec3, Vec3>> read_grains_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::map<long, std::pair<Vec3, Vec3>> out;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
    out[static_cast<long>(v[0])] = {Vec3(v[2], v[3], v[4]), Vec3(v[5], v[6], v[7])};
  }
  return out;
}

class LammpsPeer : public ::testing::TestWithParam<double> {
 protected:
  void SetUp() override {
    // A missing peer fails: a skipped comparison would pass unseen.
    if (testing::lammps_executable().empty())
      FAIL() << "LAMMPS (lmp) not found: install the Debian package 'lammps' (scripts/install-deps.sh installs it; "
                "`make check` runs it) to run the peer comparison";
  }
};

// Static forces and stress, in a cubic cell (shear 0) and a sheared,
// triclinic one (shear 0.02: exercises the rotation into LAMMPS's frame).
TEST_P(LammpsPeer, StaticForcesAndStressAgreeToRoundOff) {
  const double shear = GetParam();
  double dt = 0.0;
  System s = compressed_packing(dt);
  Mat3 de = Mat3::Zero();
  de(0, 1) = de(1, 0) = 0.5 * shear;
  for (auto& x : s.particles().position) x = (Mat3::Identity() + de) * x;
  s.cell().deform(de);
  const auto dir = testing::scratch_dir(fmt::format("lammps_static_{}", shear));
  io::write_lammps_dump(dir / "packing.dump", s.cell(), s.particles(), 0);
  io::write_lammps_data(dir / "packing.data", s.cell(), s.particles());

  const std::string cmd = fmt::format("'{}' forces --in '{}' --out '{}' --friction-coefficient {} > '{}' 2>&1", std::getenv("GRANPACK_BIN"),
                                      (dir / "packing.dump").string(), (dir / "forces").string(), kFriction, (dir / "forces.log").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const auto ours = read_grains_csv(dir / "forces" / "grains.csv");
  const auto peer = run_lammps(dir, "packing.data", Material{}, kFriction, 0.1 * 0.095e-3, dt, 0);
  ASSERT_EQ(ours.size(), peer.atoms.size());

  // The dump was written in LAMMPS's frame, so both codes see the same coordinates.
  double fmax = 0.0;
  for (const auto& [id, a] : peer.atoms) fmax = std::max(fmax, a.f.norm());
  ASSERT_GT(fmax, 0.0);
  double worst = 0.0;
  for (const auto& [id, a] : peer.atoms) worst = std::max(worst, (ours.at(id).first - a.f).norm());
  // Both evaluate the same closed form (Eq. (3)) in double precision; sums
  // over ~6 contacts in different orders differ by a few ulp of the
  // largest contact force, far below 1e-9.
  EXPECT_LT(worst / fmax, 1e-9);

  std::ifstream summary_file(dir / "forces" / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  Mat3 stress;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) stress(r, c) = summary["stress"][r][c];
  const double p = summary["p"];
  EXPECT_GT(p, 0.5e6);
  // Stress: same sums, 1e-9 of p for every component (off-diagonals are ~0 in the cube).
  EXPECT_LT((stress - peer.virial_stress).cwiseAbs().maxCoeff() / p, 1e-9)
      << "granpack\n" << stress << "\nLAMMPS\n" << peer.virial_stress;
}

INSTANTIATE_TEST_SUITE_P(Cells, LammpsPeer, ::testing::Values(0.0, 0.02));

// 100 steps of undamped frictional dynamics from the same positions and
// velocities. The laws differ in one place (docs/validation.md): LAMMPS
// applies the tangential force at the contact point, R_own - xi from each
// centre, granpack at R_own n (the paper's Eq. for tau); torques differ by
// the relative amount xi/R. Everything else is the same algorithm, so the
// changes of the state over the run must agree to within a few times the
// largest xi/R.
TEST_F(LammpsPeer, FrictionalRunAgreesWithinTheTorqueArmDifference) {
  double dt = 0.0;
  System packed = compressed_packing(dt);
  testing::shake(packed, 0.05, 11);
  const auto dir = testing::scratch_dir("lammps_dynamic");
  io::write_lammps_dump(dir / "packing.dump", packed.cell(), packed.particles(), 0);
  io::write_lammps_data(dir / "packing.data", packed.cell(), packed.particles());

  ContactLaw law = ContactLaw::from_material(Material{});
  law.friction = kFriction;
  io::LoadedState state = io::load_packing(dir / "packing.dump", {Material{}, law, 0.1, 3, {}});
  System& s = state.system;
  // the dump carries velocities; omega is in the dump too
  constexpr int kSteps = 100;
  prime_forces(s);
  std::map<long, testing::LammpsAtom> start;
  for (std::size_t i = 0; i < s.size(); ++i)
    start[s.particles().id[i]] = {s.particles().radius[i], s.particles().position[i], s.particles().velocity[i],
                                  s.particles().omega[i], Vec3::Zero(), Vec3::Zero()};
  const double max_xi_ratio = measure_packing(s).max_overlap_ratio;
  for (int k = 0; k < kSteps; ++k) velocity_verlet_step(s, dt, Mat3::Zero(), GlobalDamping{});
  const auto peer = run_lammps(dir, "packing.data", Material{}, kFriction, 0.1 * 0.095e-3, dt, kSteps);

  double dx_scale = 0.0, dv_scale = 0.0, dw_scale = 0.0, dx_err = 0.0, dv_err = 0.0, dw_err = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const long id = s.particles().id[i];
    const testing::LammpsAtom& a0 = start.at(id);
    const testing::LammpsAtom& a = peer.atoms.at(id);
    dx_scale = std::max(dx_scale, s.cell().minimum_image(a.x - a0.x).norm());
    dv_scale = std::max(dv_scale, (a.v - a0.v).norm());
    dw_scale = std::max(dw_scale, (a.omega - a0.omega).norm());
    dx_err = std::max(dx_err, s.cell().minimum_image(s.particles().position[i] - a.x).norm());
    dv_err = std::max(dv_err, (s.particles().velocity[i] - a.v).norm());
    dw_err = std::max(dw_err, (s.particles().omega[i] - a.omega).norm());
  }
  RecordProperty("max_xi_over_R", std::to_string(max_xi_ratio));
  std::printf("max xi/R %.3e; relative differences of the changes: x %.3e, v %.3e, omega %.3e\n", max_xi_ratio,
              dx_err / dx_scale, dv_err / dv_scale, dw_err / dw_scale);
  const double tolerance = 5.0 * max_xi_ratio;
  EXPECT_LT(dx_err / dx_scale, tolerance);
  EXPECT_LT(dv_err / dv_scale, tolerance);
  EXPECT_LT(dw_err / dw_scale, tolerance);
}

}  // namespace
}  // namespace granpack

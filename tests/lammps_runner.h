// Runs Debian's LAMMPS (`lmp`, granpack's peer) on a configuration
// granpack wrote as a LAMMPS data file, with the contact law that matches
// granpack's (docs/validation.md):
//   pair granular hertz/material E 0 nu  (E = 2 mu_g (1 + nu_g), no damping)
//   tangential mindlin/force NULL 0 mu_f (history stored as a force, like Eq. (38))
// and returns the per-atom state of a dump written at the end of the run.
#pragma once

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/material.h"
#include "core/types.h"

namespace granpack::testing {

inline std::string lammps_executable() {
#ifdef GRANPACK_LAMMPS
  if (std::filesystem::exists(GRANPACK_LAMMPS)) return GRANPACK_LAMMPS;
#endif
  return "";
}

struct LammpsAtom {
  double radius;
  Vec3 x, v, omega, f, torque;
};

struct LammpsResult {
  std::map<long, LammpsAtom> atoms;
  Mat3 virial_stress = Mat3::Zero();  // LAMMPS pressure tensor, virial part only (compressive positive)
};

// Runs `steps` steps of nve/sphere with time step dt (0 steps: forces only).
inline LammpsResult run_lammps(const std::filesystem::path& dir, const std::string& data_file, const Material& m,
                               double friction, double skin, double dt, int steps) {
  std::ofstream in(dir / "in.granpack");
  in << "units si\natom_style sphere\nboundary p p p\ncomm_modify vel yes\natom_modify map array\n"
     << "read_data " << data_file << "\n"
     << fmt::format("pair_style granular\npair_coeff * * hertz/material {:.17g} 0.0 {:.17g} tangential mindlin/force NULL 0.0 {:.17g} damping viscoelastic\n",
                    m.youngs_modulus(), m.poisson, friction)
     << fmt::format("neighbor {:.17g} bin\nneigh_modify delay 0 every 1 check yes\n", skin)
     << fmt::format("timestep {:.17g}\nfix 1 all nve/sphere\n", dt)
     << "compute sv all pressure NULL virial\nthermo_style custom step c_sv[1] c_sv[2] c_sv[3] c_sv[4] c_sv[5] c_sv[6]\n"
     << "thermo_modify format float %.17g\n"
     << fmt::format("dump d all custom {} final.dump id radius x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz\n", std::max(steps, 1))
     << "dump_modify d format float %.17g sort id\n"
     << fmt::format("run {}\n", steps);
  in.close();
  const std::string cmd =
      fmt::format("cd '{}' && OMP_NUM_THREADS=1 '{}' -nocite -log lammps.log -in in.granpack > lammps.out 2>&1", dir.string(), lammps_executable());
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("LAMMPS failed: see " + (dir / "lammps.out").string());

  LammpsResult r;
  std::ifstream dump(dir / "final.dump");
  std::string line;
  long last_step = -1;
  while (std::getline(dump, line)) {
    if (line == "ITEM: TIMESTEP") {
      std::getline(dump, line);
      last_step = std::stol(line);
      r.atoms.clear();
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      continue;
    } else if (line.rfind("ITEM:", 0) == 0) {
      std::getline(dump, line);  // skip the item's first value line (box lines are skipped below)
    } else {
      std::istringstream s(line);
      std::vector<double> v;
      double x;
      while (s >> x) v.push_back(x);
      if (v.size() != 17) continue;  // box bounds
      LammpsAtom a{v[1], {v[2], v[3], v[4]}, {v[5], v[6], v[7]}, {v[8], v[9], v[10]}, {v[11], v[12], v[13]}, {v[14], v[15], v[16]}};
      r.atoms[static_cast<long>(v[0])] = a;
    }
  }
  if (last_step != steps) throw std::runtime_error("LAMMPS dump ends at step " + std::to_string(last_step));
  // The thermo line of the last step: step sxx syy szz sxy sxz syz.
  std::ifstream log(dir / "lammps.log");
  std::vector<double> thermo;
  while (std::getline(log, line)) {
    std::istringstream s(line);
    std::vector<double> v;
    double x;
    while (s >> x) v.push_back(x);
    if (v.size() == 7 && s.eof() && static_cast<long>(v[0]) == steps) thermo = v;
  }
  if (thermo.empty()) throw std::runtime_error("no thermo line for the last step in lammps.log");
  r.virial_stress << thermo[1], thermo[4], thermo[5], thermo[4], thermo[2], thermo[6], thermo[5], thermo[6], thermo[3];
  return r;
}

}  // namespace granpack::testing

// The forces that the stiffness blocks linearise, as the contact law
// computes them: of one contact from the pair kernel, and of a whole
// configuration from the engine, after a displacement (and a strain) that
// one "step" of length 1 s carries. For finite differences of the tangent
// (test_response_stiffness.cpp, test_frictional_response.cpp).
#pragma once

#include <gtest/gtest.h>

#include "contact/pair_kernel.h"
#include "dynamics/integrator.h"
#include "response/stiffness.h"

namespace granpack::testing {

// Generalised forces (f_i, tau_i / R_i, f_j, tau_j / R_j) of one contact
// after the displacement q = (u_i, phi_i, u_j, phi_j), starting from the
// stored spring ft0 (fresh: zero). `sliding` (optional) says whether the
// Coulomb cap acted.
inline ContactVector kernel_forces(const ContactLaw& law, double Ri, double Rj, const Vec3& d0, const ContactVector& q,
                                   const Vec3& ft0 = Vec3::Zero(), bool* sliding = nullptr) {
  const Vec3 ui = q.segment<3>(0), pi = q.segment<3>(3), uj = q.segment<3>(6), pj = q.segment<3>(9);
  const Vec3 d = d0 + uj - ui;
  PairMotion m;
  m.translation = uj - ui;
  m.rotation = pi + pj;  // R_i w_i + R_j w_j with w = theta / (1 s)
  m.dt = 1.0;
  Vec3 ft = ft0;
  const PairForce f = contact_force(law, Ri, Rj, d.normalized(), d.norm(), m, ft);
  if (sliding) *sliding = f.sliding;
  ContactVector out;
  for (int a = 0; a < 3; ++a) {
    out(a) = f.on_i(a);
    out(3 + a) = f.n_cross_ft(a);
    out(6 + a) = -f.on_i(a);
    out(9 + a) = f.n_cross_ft(a);
  }
  return out;
}

// Generalised forces of the engine (forces, torque / R) after moving every
// grain by q (indexed by `dofs`) and straining the cell by e; with
// `keep_history` the stored tangential springs are the start (a frictional
// packing's own), else fresh.
inline Eigen::VectorXd engine_forces(const System& reference, const DofMap& dofs, const Eigen::VectorXd& q, const Mat3& e,
                                     bool keep_history = false) {
  System s = reference;
  if (!keep_history) s.clear_history();
  auto& p = s.particles();
  for (std::size_t g = 0; g < s.size(); ++g) {
    Vec3 u = Vec3::Zero(), phi = Vec3::Zero();
    for (int c = 0; c < 6; ++c) {
      const int k = dofs.index[g][c];
      if (k < 0) continue;
      (c < 3 ? u(c) : phi(c - 3)) = q(k);
    }
    p.position[g] = (Mat3::Identity() + e) * (p.position[g] + u);
    p.velocity[g] = u;  // dt = 1 s: the step's motion is u and R w = phi
    p.omega[g] = phi / p.radius[g];
  }
  s.cell().deform(e);
  StepIncrement inc;
  inc.dt = 1.0;  // no damping in the law: dt only scales the motion
  inc.strain = e;
  inc.has_strain = !e.isZero(0.0);
  const std::uint64_t builds = s.neighbor_builds();
  s.compute_forces(inc);
  EXPECT_EQ(s.neighbor_builds(), builds) << "a list rebuild would reorder the grains";
  Eigen::VectorXd out = Eigen::VectorXd::Zero(dofs.count);
  for (std::size_t g = 0; g < s.size(); ++g)
    for (int c = 0; c < 6; ++c)
      if (dofs.index[g][c] >= 0) out(dofs.index[g][c]) = c < 3 ? p.force[g](c) : p.torque[g](c - 3) / p.radius[g];
  return out;
}

}  // namespace granpack::testing

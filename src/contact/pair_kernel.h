// The contact law for one pair, written once, as a stateless function of
// one contact that returns force and stiffness. It never
// sees the neighbour list: the caller supplies the geometry, the motion of
// the pair over the step, and the pair's tangential history, and gets back
// the force, the torque arm and the stiffnesses. Conventions (docs/
// conventions.md): n points from i to j; F_t is the tangential force on i;
// j receives -F_t; both torques are R_own n x F_t.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact/contact_law.h"
#include "contact/microslip.h"
#include "core/types.h"

namespace granpack {

// Motion of the pair over one step of length dt (0 for a static evaluation).
struct PairMotion {
  Vec3 translation = Vec3::Zero();  // displacement of j's centre relative to i's: (u_j - u_i) dt + de d
  Vec3 rotation = Vec3::Zero();     // (R_i w_i + R_j w_j) dt
  double dt = 0.0;
};

struct PairForce {
  Vec3 on_i = Vec3::Zero();        // total contact force on i; j receives -on_i
  Vec3 n_cross_ft = Vec3::Zero();  // torque on i is R_i n_cross_ft, on j R_j n_cross_ft
  double normal = 0.0;             // F_n including damping, >= 0
  double normal_elastic = 0.0;     // elastic F_n (Eq. (3))
  double normal_stiffness = 0.0;   // dF_n/dxi of the elastic law [N/m]
  double tangential_stiffness = 0.0;  // dF_t/d(2s) = alpha k_t (R xi)^(1/2) / 2 [N/m]
  bool sliding = false;            // the Coulomb cap was active
};

inline double reduced_radius(double Ri, double Rj) { return 2.0 * Ri * Rj / (Ri + Rj); }
inline double half_overlap(double Ri, double Rj, double r) { return 0.5 * ((Ri + Rj) - r); }

struct NormalForce {
  double force;
  double stiffness;  // dF/dxi
};

// 3. Hertz, Eq. (3): F_n = (2/3) k_n R^(1/2) xi^(3/2) = (2/3) k_n (R xi)^(1/2) xi,
// dF_n/dxi = k_n (R xi)^(1/2). sqrt_R_xi = (R xi)^(1/2). The vectorised
// pass (dynamics/contact_forces.cpp) calls this too.
inline NormalForce hertz_normal(double k_n, double xi, double sqrt_R_xi) {
  return {(2.0 / 3.0) * k_n * sqrt_R_xi * xi, k_n * sqrt_R_xi};
}

// 3. The law's normal part: Hertz, or the power law F_n = c xi^b of Appendix C.
inline NormalForce normal_elastic(const ContactLaw& law, double xi, double sqrt_R_xi, bool hertz) {
  if (hertz) return hertz_normal(law.k_n, xi, sqrt_R_xi);
  const double b = law.normal.exponent;
  const double f = law.normal.coefficient * std::pow(xi, b);
  return {f, b * f / xi};
}
inline NormalForce normal_elastic(const ContactLaw& law, double xi, double sqrt_R_xi) {
  return normal_elastic(law, xi, sqrt_R_xi, law.normal.kind == NormalLaw::Kind::Hertz);
}

// 5. The Mindlin spring, Eq. (38): dF_t = alpha k_t (R xi)^(1/2) ds, with ds
// the displacement of the contact point, half the relative displacement
// rel_t of j's contact point with respect to i's. Per unit rel_t:
// dF_t/d(rel_t) = alpha k_t (R xi)^(1/2) / 2, with alpha_k_t = alpha k_t.
// The vectorised pass, the stiffness matrix (response/stiffness.cpp) and the
// spring's energy (contact_energy.h) take it from here.
inline double mindlin_stiffness(double alpha_k_t, double sqrt_R_xi) { return 0.5 * (alpha_k_t * sqrt_R_xi); }

// Carries the stored spring force into the plane normal to the current n,
// keeping its magnitude (rotate, do not just project: docs/physics.md
// "The contact law").
inline Vec3 rotate_into_tangent_plane(const Vec3& ft, const Vec3& n) {
  const double along = ft.dot(n);
  if (along == 0.0) return ft;
  const Vec3 t = ft - along * n;
  const double t2 = t.squaredNorm();
  if (!(t2 > 0.0)) return Vec3::Zero();  // F_t parallel to n: no direction survives
  return t * std::sqrt(ft.squaredNorm() / t2);
}

// Amontons–Coulomb: |F_t| <= limit. Returns true when the cap acted.
inline bool coulomb_cap(Vec3& ft, double limit) {
  const double f2 = ft.squaredNorm();
  if (f2 <= limit * limit) return false;
  ft *= limit / std::sqrt(f2);
  return true;
}

// 1. geometry of a touching pair: half overlap xi > 0 and reduced radius R.
struct PairGeometry {
  double xi;
  double reduced_radius;
};

// One contact, parts in the order of contact_law.h (the numbers below are
// its steps). n = d / r is the unit branch vector. ft is the pair's history
// (updated); slip is the pair's microslip state, used when the law is
// TangentialLaw::Microslip (without one, that law falls back to the no-slip
// spring: a static evaluation). This is the reference kernel: it decides
// each part from the law, and it serves every law that has no vectorised
// pass of its own (dynamics/contact_forces.cpp, which cites these steps).
// Inlined into the pair loop: left to itself GCC kept it a call, and the
// call slowed the loop
// (bench/results/2026-12-25-choices-in-the-code.md, "The reference kernel inlined").
[[gnu::always_inline]] inline PairForce contact_force(const ContactLaw& law, const PairGeometry& g, const Vec3& n,
                                                      const PairMotion& motion, Vec3& ft, MicroslipState* slip = nullptr) {
  PairForce out;
  const double xi = g.xi;
  const double sqrt_R_xi = std::sqrt(g.reduced_radius * xi);
  // 2. relative displacement of j's contact point with respect to i's
  const Vec3 rel = motion.translation - motion.rotation.cross(n);
  const double rel_n = rel.dot(n);
  const Vec3 rel_t = rel - rel_n * n;
  // 3. normal elastic
  const NormalForce elastic = normal_elastic(law, xi, sqrt_R_xi);
  out.normal_elastic = elastic.force;
  out.normal_stiffness = elastic.stiffness;
  double fn = elastic.force;
  // 4. normal damping: dxi/dt = -(1/2) dr/dt; no attraction
  const bool damped = law.has_contact_damping() && motion.dt > 0.0;
  if (damped && (law.damping.beta_n > 0.0 || law.damping.brilliantov_A > 0.0)) {
    const double xi_rate = -0.5 * rel_n / motion.dt;
    const double beta = law.damping.beta_n + (2.0 / 3.0) * law.damping.brilliantov_A * law.k_n * sqrt_R_xi;
    fn = std::max(0.0, fn + beta * xi_rate);
  }
  out.normal = fn;
  out.on_i = -fn * n;
  if (!law.has_tangential()) {
    ft.setZero();
    return out;
  }
  // 5. tangential: the Mindlin spring, or Appendix A's microslip
  out.tangential_stiffness = mindlin_stiffness(law.alpha * law.k_t, sqrt_R_xi);
  // The spring is worked on in a local and stored once: through the
  // reference every update went to memory (the history may alias the inputs;
  // bench/results/2026-12-25-choices-in-the-code.md, "The spring in a local").
  Vec3 spring = rotate_into_tangent_plane(ft, n);
  if (law.tangential == TangentialLaw::Microslip && slip) {  // Appendix A
    slip->direction = rotate_into_tangent_plane(slip->direction, n);
    microslip_increment(2.0 * out.tangential_stiffness, 0.5 * rel_t, elastic.force, law.friction, spring, *slip);
  } else {
    spring += out.tangential_stiffness * rel_t;
  }
  // 6. Coulomb cap on the stored spring
  out.sliding = coulomb_cap(spring, law.friction * elastic.force);
  ft = spring;
  // 7. tangential damping (acts now, not stored)
  Vec3 ft_total = spring;
  if (damped && law.damping.beta_t > 0.0) ft_total += law.damping.beta_t * (0.5 * rel_t / motion.dt);
  // 8. force and torque arm
  out.on_i += ft_total;
  out.n_cross_ft = n.cross(ft_total);
  return out;
}

// The same for grains of radii R_i, R_j at distance r < R_i + R_j.
inline PairForce contact_force(const ContactLaw& law, double Ri, double Rj, const Vec3& n, double r,
                               const PairMotion& motion, Vec3& ft, MicroslipState* slip = nullptr) {
  return contact_force(law, PairGeometry{half_overlap(Ri, Rj, r), reduced_radius(Ri, Rj)}, n, motion, ft, slip);
}

}  // namespace granpack

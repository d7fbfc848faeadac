// The contact law's parameters (docs/physics.md "The contact law"). A law
// is composed of named parts,
// evaluated for each contact in this fixed order (see pair_kernel.h):
//   1. geometry          n, r, half overlap xi, reduced radius R
//   2. relative motion   displacement of j's contact point relative to i's
//   3. normal elastic    Hertz, Eq. (3) (or the power law of Appendix C)
//   4. normal damping    linear beta_n dxi/dt or Brilliantov, Eq. (B1)
//   5. tangential        Mindlin incremental spring, Eq. (38), history
//                        rotated into the current tangent plane; or the
//                        Mindlin–Deresiewicz microslip law (Appendix A,
//                        contact/microslip.h)
//   6. Coulomb cap       |F_t| <= mu_f F_n (elastic F_n)
//   7. tangential damping beta_t ds/dt (not stored in the history)
//   8. torques           tau = R_own n_out x F_t
// Normal goes first because the tangential stiffness and the Coulomb limit
// both depend on the current normal overlap and force.
#pragma once

#include <string>

#include "core/material.h"

namespace granpack {

struct NormalLaw {
  enum class Kind { Hertz, PowerLaw };
  Kind kind = Kind::Hertz;
  double coefficient = 0.0;  // c in F_n = c xi^b [N / m^b] (power law only)
  double exponent = 1.5;     // b in [1, 3/2] (power law only)
};

// Mindlin: the no-slip spring of Eq. (38), sliding only at the Coulomb cap.
// Microslip: Mindlin–Deresiewicz / Thornton–Randall (Appendix A).
enum class TangentialLaw { None, Mindlin, Microslip };
const char* to_string(TangentialLaw law);
// "none", "mindlin", "microslip"; throws InputError naming `key` otherwise.
TangentialLaw tangential_law_from_string(const std::string& name, const std::string& key);

struct ContactDamping {
  double beta_n = 0.0;         // linear normal damping, F = beta_n dxi/dt [N s/m]
  double beta_t = 0.0;         // linear tangential damping, F = beta_t ds/dt [N s/m]
  double brilliantov_A = 0.0;  // Eq. (B1) relaxation time A [s]
};

struct ContactLaw {
  double k_n = 0.0;  // 4 mu_g / (1 - nu_g) [Pa]
  double k_t = 0.0;  // 8 mu_g / (2 - nu_g) [Pa]
  NormalLaw normal;
  TangentialLaw tangential = TangentialLaw::Mindlin;
  double alpha = 1.0;     // scale of the tangential stiffness, in [0, 1] (Eq. (38))
  double friction = 0.3;  // Coulomb coefficient mu_f
  ContactDamping damping;

  static ContactLaw from_material(const Material& material);
  // Frictionless grains: no tangential force at all (k_t = 0 preparation).
  static ContactLaw frictionless(const Material& material);

  bool has_tangential() const { return tangential != TangentialLaw::None && alpha > 0.0; }
  bool has_contact_damping() const {
    return damping.beta_n > 0.0 || damping.beta_t > 0.0 || damping.brilliantov_A > 0.0;
  }
  void validate() const;  // throws InputError naming the key
  std::string describe() const;
};

}  // namespace granpack

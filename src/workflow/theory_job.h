// The theories of the paper on plain numbers or on a packing, as `granpack
// theory` prints them and granpack.theory returns them (docs/theory.md;
// the theory functions: src/theory). Every value is checked by the theory
// functions, which throw InputError naming the parameter, its value and the
// allowed range. With a packing (its TheoryInputs, measure/theory_inputs.h)
// the material, the dimension, p, the contact density phi_nr Z_nr and the
// contacts come from it. Defaults that depend on the dimension (p, phi, Z,
// Z_c) are set once it is known.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/material.h"
#include "measure/theory_inputs.h"

namespace granpack {

struct TheoryRequest {
  // The grains [Pa], [-], [kg/m^3]; default glass (core/material.h, docs/physics.md "Grains").
  double mu_g = Material{}.shear_modulus, nu_g = Material{}.poisson, rho_g = Material{}.density;
  // Unset: the dimension's default (3D: 1e5 Pa, 0.64, 6; 2D: 20 Pa m, the
  // line pressure of 1e5 Pa on grains of 2R = 0.2 mm, 0.84, 4).
  std::optional<double> p, phi, Z;
  double alpha = 1.0, radius = 1e-4;  // radius: the default grains' mean (docs/physics.md "Grains")
  std::optional<int> dim;          // unset: 3, or the packing's
  std::optional<double> phi_mass;  // the phi of rho = phi rho_g (sound speeds); unset: phi
  bool corrected = false;          // emt: Z(p), phi(p) fits
  double Zc = -1, p0 = -1, a = -1, phic = -1, p1 = -1, b = -1;  // < 0: the paper's fits
  double a1 = 0.0;                                             // gap: gap density [1/m]
  std::vector<std::pair<double, double>> fit;                  // gap: measured (p, K) to fit a_1 to
  std::vector<std::pair<double, double>> contacts{{6.0, 1.0}};  // scema: (Z, fraction) of the grains
  int grains = 1000, contacts_per_grain = 6;                   // single-particle: the synthetic set
  std::string directions = "random";
  unsigned long long seed = 1;
  std::vector<double> alphas{0.0, 0.25, 0.5, 0.75, 1.0};       // single-particle
  std::optional<double> K, mu, vp, vs;                         // acoustics: a pair of them
  std::optional<TheoryInputs> packing;  // emt, scema, single-particle: instead of the numbers
  std::string source;                   // the packing's file (named in the report)
};

// The theory inputs of the packing in a packing.h5 (InputError naming it).
TheoryInputs theory_inputs_of_file(const std::string& path);

nlohmann::json emt_report(const TheoryRequest& request);              // EMT, Eqs. (12), (14); corrected: Z(p), phi(p)
nlohmann::json gap_report(const TheoryRequest& request);              // gap EMT, Eqs. (35)-(37)
nlohmann::json scema_report(const TheoryRequest& request);            // sc-EMA, Eqs. (39)-(44)
nlohmann::json single_particle_report(const TheoryRequest& request);  // Eqs. (53)-(60)
nlohmann::json acoustics_report(const TheoryRequest& request);        // Eqs. (1), (2) either way

}  // namespace granpack

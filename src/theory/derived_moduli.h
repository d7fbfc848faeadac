// What follows from K and mu, computed in one place for every report
// (moduli, theory, Python): K/mu, Poisson's ratio (3D: the standard form,
// and the form printed before Eq. (18), docs/theory.md "Misprint fixed";
// 2D: the plane form) and the sound speeds of Eqs. (1), (2) with
// rho = phi rho_g (3D). Undefined values (mu <= 0, K < 0, NaN) are null.
#pragma once

#include <nlohmann/json.hpp>

namespace granpack::theory {

// {"K_over_mu", "poisson", "poisson_as_printed_in_paper" (3D), "v_p", "v_s"}
nlohmann::json derived_moduli_json(double K, double mu, int dim, double phi, double rho_g);

}  // namespace granpack::theory

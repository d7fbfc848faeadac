// Relations between the isotropic elastic constants (docs/theory.md).
// Units: whatever K and mu carry (Pa in 3D, Pa m in 2D); the ratios are
// dimensionless.
#pragma once

namespace granpack::theory {

// Standard 3D isotropic Poisson ratio
//   nu = (3K - 2mu) / (2(3K + mu)) = (K - 2mu/3) / (2(K + mu/3)).
// This is the form that yields the closed form of Eq. (18).
double poisson_ratio_3d(double bulk, double shear);

// The general formula as printed before Eq. (18) of the paper,
//   nu = (K - 2mu/3) / (2(K - mu/3)),
// a misprint (docs/physics.md): "K - mu/3" should read "K + mu/3". Kept only so
// the report can show that the paper's simulated nu ~ 0.27 at K/mu ~ 1.05
// follows from this form (the standard form gives nu ~ 0.14 there).
double poisson_ratio_3d_as_printed(double bulk, double shear);

// 2D (in-plane) isotropic Poisson ratio nu = (K - mu) / (K + mu), with the
// 2D bulk modulus K = lambda + mu (p = K eps_kk).
double poisson_ratio_2d(double bulk, double shear);

}  // namespace granpack::theory

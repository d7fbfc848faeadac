// The structure of a packing (docs/analysis.md "Structure"): bond
// orientational order over geometric neighbours, to tell an amorphous
// packing from a crystal or a polycrystal.
//
// Neighbours: grains j with |x_j - x_i| < kNeighbourReach (R_i + R_j)
// (minimum image), contacts or not: the shell of nearest neighbours, which
// ends before the second shell of every lattice below (FCC and HCP at
// 2^(1/2) d, the square lattice at 2^(1/2) d, BCC's second shell at
// 1.155 d lies inside it, so BCC counts 8 + 6 neighbours). A grain with four
// contacts still shows its order this way; contacts alone would not.
//
// 2D: psi6(i) = (1/n_i) sum_j exp(6 i theta_ij), theta_ij the angle of the
// bond to x; the local order is |psi6(i)|, the global order |<psi6>| over
// the measured grains (of order N^(-1/2) for a random packing).
// 3D: Steinhardt's q_6m(i) = (1/n_i) sum_j Y_6m(r_ij) (GSL's spherical
// harmonics); the local order q6(i) = (4 pi/13 sum_m |q_6m(i)|^2)^(1/2), the
// global Q6 the same of the mean q_6m over all bonds of the measured grains.
// For n_i random directions <q6^2> = <|psi6|^2> = 1/n_i.
//
// Crystal-like grains, ten Wolde, Ruiz-Montero and Frenkel's bond
// criterion (J. Chem. Phys. 104, 9932 (1996)): a bond ij is ordered when
// the normalised correlation Re(q_6(i) . q_6(j)*) / (|q_6(i)| |q_6(j)|)
// exceeds kOrderedBond, and a grain is crystal-like when at least
// kCrystalBonds3D of its bonds are ordered (the thresholds of Auer and
// Frenkel, J. Chem. Phys. 120, 3015 (2004), for hard spheres). In 2D the
// same with the single component psi6, whose correlation is the cosine of
// the phase difference: one component lines up by chance far more often
// than thirteen, so a crystal-like grain needs kCrystalBonds2D ordered
// bonds, the six of the triangular lattice (with four, the amorphous 2D
// default mixture counted a fifth of its grains crystal-like; measured in
// bench/results/2026-12-25-structure.md). A packing whose crystal-like
// fraction (of its measured grains) exceeds kCrystallineFraction is
// "crystalline", otherwise "amorphous" (the same file: amorphous packings
// stay below 0.03 in both dimensions, crystallised ones above 0.3).
// Rattlers (measure/coordination.h) are neighbours of the others, but get
// no value and do not count in the fractions.
#pragma once

#include <complex>
#include <string>
#include <vector>

#include "dynamics/system.h"

namespace granpack {

inline constexpr double kNeighbourReach = 1.3;
inline constexpr double kOrderedBond = 0.7;
inline constexpr int kCrystalBonds3D = 7;
inline constexpr int kCrystalBonds2D = 6;
inline constexpr double kCrystallineFraction = 0.1;

struct Structure {
  bool measured = false;  // false: the cell is narrower than two neighbour shells (see note)
  std::string note;
  int dim = 3;
  std::vector<double> local_order;  // per grain: |psi6| (2D) or q6 (3D); NaN for rattlers and grains without neighbours
  std::vector<bool> crystal_like;   // per grain
  std::vector<int> neighbours;      // per grain: its geometric neighbours
  std::size_t grains = 0;           // measured: non-rattlers with neighbours
  double mean_neighbours = 0.0;     // over the measured grains
  double mean_local_order = 0.0;    // over the measured grains
  double global_order = 0.0;        // |<psi6>| (2D) or Q6 (3D)
  double crystal_like_fraction = 0.0;
  bool crystalline() const { return measured && crystal_like_fraction > kCrystallineFraction; }
};

// is_rattler: per grain (measure/coordination.h); empty: no rattlers.
Structure measure_structure(const System& system, const std::vector<bool>& is_rattler);

}  // namespace granpack

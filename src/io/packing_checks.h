// Plausibility checks of a packing read from a file (packing.h5, LAMMPS
// dump), shared by the readers. Each returns the problem in words, or an
// empty string; the reader puts the file and the place (line, dataset,
// grain) in front. A refused file exits 2 (InputError).
#pragma once

#include <filesystem>
#include <string>

#include "core/cell.h"
#include "core/types.h"

namespace granpack::io {

// Reduced coordinates a grain may have: a little outside [0, 1] is normal
// (positions are wrapped only when the neighbour list is rebuilt); further
// out means a wrong cell or a corrupt position.
inline constexpr double kReducedMin = -0.5, kReducedMax = 1.5;
// Largest ratio of the cell's longest to its shortest singular value (of
// the dim x dim block): far beyond any sheared, basis-reduced cell, and
// far below where the inverse cell loses all its digits.
inline constexpr double kMaxCellCondition = 1e6;

// H: finite, volume finite and > 0, not degenerate; in 2D block-diagonal
// with H_zz = 1.
std::string cell_problem(int dim, const Mat3& H);
// Radius finite and > 0, position finite, inside the cell as above, and in
// 2D in the plane z = 0.
std::string grain_problem(const Cell& cell, double radius, const Vec3& position);

// Before a packing file is read: MissingFile where `path` is not there;
// InputError where it is a directory (naming its packing.h5, where there is
// one) or a VTK file (a format granpack writes for viewing, not one it reads).
void require_packing_file(const std::filesystem::path& path);

}  // namespace granpack::io

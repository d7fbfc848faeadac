#include "io/packing_checks.h"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>

#include "core/error.h"

namespace granpack::io {

std::string cell_problem(int dim, const Mat3& H) {
  if (dim != 2 && dim != 3) return fmt::format("dim = {}: allowed 2 or 3", dim);
  if (!H.allFinite()) return "the cell matrix has non-finite entries";
  if (dim == 2 && (H(0, 2) != 0.0 || H(1, 2) != 0.0 || H(2, 0) != 0.0 || H(2, 1) != 0.0 || H(2, 2) != 1.0))
    return "a 2D cell matrix must be block-diagonal with H_zz = 1";
  const Eigen::MatrixXd block = H.topLeftCorner(dim, dim);
  const double volume = block.determinant();
  // A finite H can still have an infinite volume (entries near 1e300), and
  // then an inverse of NaNs.
  if (!(volume > 0.0) || !std::isfinite(volume))
    return fmt::format("the cell has volume {} (must be finite and > 0, cell vectors right-handed)", volume);
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(block).singularValues();
  const double condition = sigma.maxCoeff() / sigma.minCoeff();
  if (!(condition < kMaxCellCondition))
    return fmt::format("the cell is degenerate: its longest and shortest extents differ by a factor {:.3g} (at most {:.0g})",
                       condition, kMaxCellCondition);
  return {};
}

std::string grain_problem(const Cell& cell, double radius, const Vec3& x) {
  if (!(radius > 0.0) || !std::isfinite(radius)) return fmt::format("radius {} must be a finite number > 0 [m]", radius);
  if (!x.allFinite()) return fmt::format("position ({}, {}, {}) is not finite", x.x(), x.y(), x.z());
  if (cell.dim() == 2 && x.z() != 0.0) return fmt::format("z = {} but a 2D packing lies in the plane z = 0", x.z());
  const Vec3 s = cell.reduced(x);
  for (int k = 0; k < cell.dim(); ++k)
    if (!(s[k] >= kReducedMin && s[k] <= kReducedMax))
      return fmt::format("position ({:.6g}, {:.6g}, {:.6g}) lies outside the cell (reduced coordinate {} = {:.6g}, allowed [{}, {}])",
                         x.x(), x.y(), x.z(), k, s[k], kReducedMin, kReducedMax);
  return {};
}

void require_packing_file(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  const std::string name = path.string();
  if (!fs::exists(path)) throw MissingFile(fmt::format("{}: no such file", name));
  if (fs::is_directory(path)) {
    const fs::path inside = path / "packing.h5";
    throw InputError(fmt::format("{}: a directory, not a packing file (packing.h5, a LAMMPS dump or data file){}", name,
                                 fs::exists(inside) ? fmt::format("; its packing is {}", inside.string()) : ""));
  }
  if (path.extension() == ".vtk")
    throw InputError(fmt::format("{}: a VTK file, which granpack writes for viewing (ParaView) but does not read; read the "
                                 "packing.h5 or LAMMPS file it was written from",
                                 name));
}

}  // namespace granpack::io

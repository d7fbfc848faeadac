#include "core/memory_estimate.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace granpack {

namespace {

// Half-list pairs per grain of a jammed packing at skin 0.1 R_min, as
// measured (bench/results/2026-12-25-choices-in-the-code.md, "Memory estimate calibration");
// pairs reach to R_i + R_j + skin, so other skins scale with the cut-off volume.
double pairs_per_grain(int dim, double skin_fraction) {
  const double at_default = dim == 3 ? 3.5 : 2.2;
  return at_default * std::pow((2.0 + skin_fraction) / 2.1, dim);
}

// Reads "Key: value kB" from /proc/meminfo; negative when absent.
double meminfo_bytes(const std::string& key) {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ":", 0) == 0) {
      std::istringstream s(line.substr(key.size() + 1));
      double kb = -1.0;
      s >> kb;
      return kb * 1024.0;
    }
  return -1.0;
}

// A number in a cgroup file ("max" or absent: negative).
double cgroup_number(const char* file) {
  std::ifstream in(std::string("/sys/fs/cgroup/") + file);
  double v = -1.0;
  if (!(in >> v)) return -1.0;
  return v;
}

}  // namespace

MemoryEstimate system_memory(double n, int dim, double skin_fraction) {
  const double pairs = pairs_per_grain(dim, skin_fraction);
  MemoryEstimate e;
  e.bytes = n * (kBytesPerGrain + pairs * kBytesPerPair);
  e.breakdown = fmt::format("{:.4g} grains x ({:.0f} B + {:.2g} neighbour pairs x {:.0f} B)", n, kBytesPerGrain, pairs,
                            kBytesPerPair);
  return e;
}

MemoryEstimate factor_memory(double n_dof, double nnz, int dim) {
  // nnz(L) of a nested-dissection ordering: ~ n^(4/3) for a 3D network,
  // ~ n log2 n in 2D, times the nonzeros per column of the matrix; 8 B per
  // value + 4 B per row index + supernodal padding (16 B per nonzero, from a
  // measured peak; bench/results/2026-12-25-choices-in-the-code.md,
  // "Memory estimate calibration"), plus the matrix and CHOLMOD's workspace.
  const double per_column = nnz / std::max(n_dof, 1.0);
  const double fill = dim == 3 ? std::cbrt(n_dof) : std::log2(std::max(n_dof, 2.0));
  const double factor_nnz = per_column * n_dof * fill;
  MemoryEstimate e;
  e.bytes = 16.0 * factor_nnz + 24.0 * nnz + 64.0 * n_dof;
  e.breakdown = fmt::format("Cholesky factor of {:.4g} unknowns: about {:.3g} nonzeros x 16 B", n_dof, factor_nnz);
  return e;
}

MemoryEstimate conjugate_gradient_memory(double n_dof, double nnz) {
  // Both triangles (2 nnz - n_dof entries, ~12 B each) in three copies (the
  // stiffness, its Jacobi-scaled form, the row-major one the products
  // run on) and about 40 vectors of n_dof (right-hand sides, iterates,
  // residuals, directions and their products for each strain).
  MemoryEstimate e;
  e.bytes = 3.0 * 12.0 * (2.0 * nnz) + 40.0 * 8.0 * n_dof;
  e.breakdown = fmt::format("conjugate gradients on {:.4g} unknowns: three copies of {:.3g} matrix entries", n_dof, 2.0 * nnz);
  return e;
}

MemoryEstimate operator+(const MemoryEstimate& a, const MemoryEstimate& b) {
  return {a.bytes + b.bytes, a.breakdown + " + " + b.breakdown};
}

MemoryEstimate operator*(double copies, const MemoryEstimate& e) {
  return {copies * e.bytes, fmt::format("{:g} x [{}]", copies, e.breakdown)};
}

AvailableMemory available_memory() {
  AvailableMemory a;
  if (const double m = meminfo_bytes("MemAvailable"); m >= 0.0) {
    a = {m, "MemAvailable in /proc/meminfo"};
  } else {
    a = {static_cast<double>(sysconf(_SC_AVPHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE)),
         "sysconf(_SC_AVPHYS_PAGES)"};
  }
  if (const double limit = cgroup_number("memory.max"); limit >= 0.0) {
    const double left = limit - std::max(cgroup_number("memory.current"), 0.0);
    if (left < a.bytes) a = {left, "the cgroup limit /sys/fs/cgroup/memory.max less memory.current"};
  }
  if (const char* cap = std::getenv("GRANPACK_MEMORY_LIMIT")) {
    char* end = nullptr;
    const double v = std::strtod(cap, &end);
    if (*cap == '\0' || *end != '\0' || !(v > 0.0))
      throw InputError(fmt::format("GRANPACK_MEMORY_LIMIT = '{}': must be a number of bytes > 0", cap));
    if (v < a.bytes) a = {v, "GRANPACK_MEMORY_LIMIT"};
  }
  return a;
}

void require_memory(const std::string& what, const MemoryEstimate& estimate) {
  const AvailableMemory available = available_memory();
  const double needed = estimate.bytes + kProgramBytes;
  if (needed <= available.bytes) return;
  throw InputError(fmt::format("{}: the run would need about {:.3g} bytes of memory ({} + {:.0f} MB for the program), more "
                               "than the {:.3g} bytes available ({})",
                               what, needed, estimate.breakdown, kProgramBytes / 1e6, available.bytes, available.source));
}

}  // namespace granpack

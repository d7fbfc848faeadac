// Resource limits (docs/robustness-input.md "Resource limits"): a run that
// would need more memory than the
// machine has is refused before it allocates anything (exit 2), with the
// estimate. The estimates are upper-end figures for a jammed packing,
// calibrated on measured peak RSS and kept above it
// (bench/results/2026-12-25-choices-in-the-code.md, "Memory estimate calibration"):
//   grains          kBytesPerGrain per grain (SoA arrays, list reference,
//                   per-grain constants, the temporaries of a rebuild and
//                   of the measurements)
//   neighbour list  pairs per grain (3.5 in 3D and 2.2 in 2D at skin 0.1
//                   R_min, measured on jammed packings, scaled with the
//                   cut-off volume for other skins) x kBytesPerPair
//   factor          linear response: CHOLMOD's L, nnz(L) ~ c n_dof^(4/3)
//                   (nested-dissection fill of a 3D network; 2D: n log n),
//                   or, where conjugate gradients can stand in for it,
//                   the matrix in three copies and a few dozen vectors
//   program         kProgramBytes (code, libraries, thread stacks)
// Available memory: MemAvailable (/proc/meminfo, else sysconf), lowered by
// a cgroup v2 limit and by GRANPACK_MEMORY_LIMIT (bytes) when set.
#pragma once

#include <cstddef>
#include <string>

namespace granpack {

inline constexpr double kBytesPerGrain = 1000.0;
inline constexpr double kBytesPerPair = 250.0;
inline constexpr double kProgramBytes = 64e6;

struct MemoryEstimate {
  double bytes = 0.0;
  std::string breakdown;  // "N grains x (1000 B + ...)" for the message
};

// A System of n grains with its neighbour list (skin as a fraction of R_min).
MemoryEstimate system_memory(double n, int dim, double skin_fraction = 0.1);
// The sparse Cholesky factor of a stiffness matrix with n_dof unknowns and
// nnz nonzeros in its upper triangle.
MemoryEstimate factor_memory(double n_dof, double nnz, int dim);
// Conjugate gradients on the same matrix (response/shifted_solve.h), six right-hand sides.
MemoryEstimate conjugate_gradient_memory(double n_dof, double nnz);
// Sum of estimates (e.g. several runs at once).
MemoryEstimate operator+(const MemoryEstimate& a, const MemoryEstimate& b);
MemoryEstimate operator*(double copies, const MemoryEstimate& e);

struct AvailableMemory {
  double bytes = 0.0;
  std::string source;  // where the figure comes from
};
AvailableMemory available_memory();

// Throws InputError "<what>: the run needs about X bytes (<breakdown>), more
// than the Y bytes available (<source>)" when the estimate plus the program
// does not fit.
void require_memory(const std::string& what, const MemoryEstimate& estimate);

}  // namespace granpack

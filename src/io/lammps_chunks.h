// LAMMPS `fix ave/chunk ... file` output read back (the per-plane signals
// of protocol/lammps_pulse.h): after three comment lines, one block per
// output step,
//   <timestep> <number of chunks> <total count>
//   <chunk id> <count> <value>          (one line per chunk)
// with one value per chunk (the deck averages one per-atom quantity).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace granpack::io {

struct ChunkFrame {
  std::int64_t timestep = 0;
  std::vector<long> chunk;      // chunk ids (from 1)
  std::vector<double> count;    // atoms in each
  std::vector<double> value;    // their mean of the quantity
};

// InputError naming the file and the line for anything else.
std::vector<ChunkFrame> read_ave_chunk(const std::filesystem::path& path);

}  // namespace granpack::io

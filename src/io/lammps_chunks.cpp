#include "io/lammps_chunks.h"

#include <string>

#include "io/line_reader.h"

namespace granpack::io {

std::vector<ChunkFrame> read_ave_chunk(const std::filesystem::path& path) {
  LineReader in(path, "fix ave/chunk output");
  std::vector<ChunkFrame> frames;
  while (const std::optional<std::string> line = in.maybe_next()) {
    if (line->empty() || (*line)[0] == '#') continue;
    const std::vector<std::string> head = split_words(*line);
    if (head.size() != 3) in.fail(fmt::format("expected 'timestep chunks total-count', got '{}'", *line));
    ChunkFrame f;
    f.timestep = in.integer(head[0], "timestep");
    const long long chunks = in.integer(head[1], "number of chunks");
    if (chunks < 0) in.fail(fmt::format("number of chunks {} is negative", chunks));
    for (long long c = 0; c < chunks; ++c) {
      const std::vector<std::string> row = in.words("a chunk's 'id count value'", 3);
      f.chunk.push_back(static_cast<long>(in.integer(row[0], "chunk id")));
      f.count.push_back(in.real(row[1], "chunk count"));
      f.value.push_back(in.real(row[2], "chunk value"));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace granpack::io

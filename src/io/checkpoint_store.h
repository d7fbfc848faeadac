// A run's checkpoint on disk (docs/robustness.md "Checkpoints"), in
// DIR/checkpoint/:
//   state.h5            the live state, a packing.h5 (io/state_file.h) whose
//                       `protocol` attribute names the generation g
//   progress-<g>.json   the command's options and the protocol's progress
//   <name>-<g>.h5       further states the protocol needs (e.g. accepted-<g>.h5)
// A checkpoint is written in that order, each file atomically (temp +
// rename); renaming state.h5 commits generation g, and only then are the
// files of other generations removed. A kill at any moment therefore
// leaves one complete checkpoint, the new or the previous one.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>

#include "io/state_file.h"

namespace granpack::io {

struct Checkpoint {
  LoadedState state;
  nlohmann::json progress;
  std::map<std::string, System> extras;
  std::uint64_t generation = 0;
};

class CheckpointStore {
 public:
  explicit CheckpointStore(const std::filesystem::path& run_dir);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path state_path() const { return dir_ / "state.h5"; }
  bool exists() const;

  void write(const System& system, RunRecord record, const nlohmann::json& progress,
             const std::vector<std::pair<std::string, const System*>>& extras);
  // Throws InputError naming the missing or malformed file.
  Checkpoint read();
  // The next write follows generation `g` (a resumed run writing into the same directory).
  void continue_after(std::uint64_t g) { generation_ = g; }
  void remove();  // the run has ended: its checkpoint is spent

 private:
  std::filesystem::path dir_;
  std::uint64_t generation_ = 0;  // of the last checkpoint written or read
};

}  // namespace granpack::io

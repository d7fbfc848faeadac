#include "io/checkpoint_store.h"

#include <fmt/format.h>

#include <fstream>

#include "core/error.h"
#include "io/atomic_write.h"

namespace granpack::io {

namespace {

constexpr const char* kCheckpointFormat = "granpack-checkpoint";

std::string extra_name(const std::string& name, std::uint64_t g) { return fmt::format("{}-{}.h5", name, g); }
std::string progress_name(std::uint64_t g) { return fmt::format("progress-{}.json", g); }

}  // namespace

CheckpointStore::CheckpointStore(const std::filesystem::path& run_dir) : dir_(run_dir / "checkpoint") {}

bool CheckpointStore::exists() const { return std::filesystem::exists(state_path()); }

void CheckpointStore::write(const System& system, RunRecord record, const nlohmann::json& progress,
                            const std::vector<std::pair<std::string, const System*>>& extras) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw InputError(fmt::format("{}: cannot create the checkpoint directory ({})", dir_.string(), ec.message()));
  const std::uint64_t g = generation_ + 1;
  nlohmann::json names = nlohmann::json::array();
  for (const auto& [name, state] : extras) {
    write_state_file(dir_ / extra_name(name, g), *state, record);
    names.push_back(name);
  }
  write_text_atomically(dir_ / progress_name(g), progress.dump() + "\n");
  record.protocol = nlohmann::json{{"format", kCheckpointFormat}, {"generation", g}, {"extras", names}}.dump();
  write_state_file(state_path(), system, record);  // commits generation g
  generation_ = g;
  for (const auto& entry : std::filesystem::directory_iterator(dir_, ec)) {
    const std::string file = entry.path().filename().string();
    const bool current = file == "state.h5" || file == progress_name(g) ||
                         std::any_of(extras.begin(), extras.end(), [&](const auto& e) { return file == extra_name(e.first, g); });
    if (!current) std::filesystem::remove(entry.path(), ec);
  }
}

Checkpoint CheckpointStore::read() {
  if (!exists()) throw InputError(fmt::format("{}: no checkpoint (state.h5 missing)", dir_.string()));
  Checkpoint c{read_state_file(state_path()), {}, {}, 0};
  nlohmann::json head;
  try {
    head = nlohmann::json::parse(c.state.record.protocol);
    if (head.at("format") != kCheckpointFormat) throw InputError("wrong format");
    c.generation = head.at("generation");
  } catch (const std::exception&) {
    throw InputError(fmt::format("{}: not a checkpoint (its protocol attribute lacks the '{}' generation)", state_path().string(),
                                 kCheckpointFormat));
  }
  const std::filesystem::path progress = dir_ / progress_name(c.generation);
  std::ifstream in(progress);
  if (!in) throw InputError(fmt::format("{}: missing (checkpoint generation {})", progress.string(), c.generation));
  try {
    c.progress = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: malformed JSON ({})", progress.string(), e.what()));
  }
  for (const auto& name : head.at("extras")) {
    const std::string n = name.get<std::string>();
    c.extras.emplace(n, std::move(read_state_file(dir_ / extra_name(n, c.generation)).system));
  }
  generation_ = c.generation;
  return c;
}

void CheckpointStore::remove() {
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

}  // namespace granpack::io

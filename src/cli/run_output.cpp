#include "cli/run_output.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

#include "core/error.h"
#include "io/atomic_write.h"

namespace granpack::cli {

RunOutput::RunOutput(std::filesystem::path dir, std::string command, LogStart start)
    : dir_(std::move(dir)), command_(std::move(command)), log_start_(start), terminal_(::isatty(STDERR_FILENO) == 1) {
  if (std::filesystem::exists(dir_) && !std::filesystem::is_directory(dir_))
    throw InputError(fmt::format("--out {}: exists and is not a directory", dir_.string()));
}

std::filesystem::path RunOutput::file(const std::string& name) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw InputError(fmt::format("--out {}: cannot create directory ({})", dir_.string(), ec.message()));
  return dir_ / name;
}

void RunOutput::log(nlohmann::json record) {
  if (!log_.is_open()) {
    log_.open(file("log.jsonl"), log_start_ == LogStart::Fresh ? std::ios::trunc : std::ios::app);
    if (!log_) throw InputError(fmt::format("{}: cannot write log.jsonl", dir_.string()));
  }
  record["command"] = command_;
  log_ << record.dump() << '\n';
  log_.flush();
}

void RunOutput::progress(const std::string& line) const {
  if (terminal_) std::fprintf(stderr, "\r\033[K%s", line.c_str());
}

void RunOutput::end_progress() const {
  if (terminal_) std::fprintf(stderr, "\n");
}

void RunOutput::write_summary(nlohmann::json summary) {
  summary["command"] = command_;
  summary["program_version"] = GRANPACK_VERSION;
  io::write_text_atomically(file("summary.json"), summary.dump(2) + "\n");
}

std::string structure_line(const nlohmann::json& summary) {
  const nlohmann::json& order = summary.at("order");
  if (!order.at("measured").get<bool>()) return fmt::format("structure {}", summary.at("structure").get<std::string>());
  return fmt::format("{} (crystal-like fraction {:.3f}, {})", summary.at("structure").get<std::string>(),
                     order.at("crystal_like_fraction").get<double>(), order.at("order_parameter").get<std::string>());
}

}  // namespace granpack::cli

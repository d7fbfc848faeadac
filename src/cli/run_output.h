// What every command writes into its --out directory (docs/cli.md "Common to every command"):
// summary.json (named fields, SI units), log.jsonl (one JSON object per line
// as the run goes), and, on a terminal, a progress line. The directory is
// created only when the first file is written, after all input has been
// checked, so bad input leaves nothing behind. A --out that exists and is
// not a directory is refused when the RunOutput is made, which every command
// does before it computes anything. A fresh run starts log.jsonl anew; a
// continued one (a resume) appends to it.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

namespace granpack::cli {

enum class LogStart { Fresh, Continued };

class RunOutput {
 public:
  RunOutput(std::filesystem::path dir, std::string command, LogStart start = LogStart::Fresh);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file(const std::string& name);  // creates dir_ on first use

  void log(nlohmann::json record);  // appends a line to log.jsonl (with "command")
  // A one-line status on stderr when it is a terminal (rewritten in place).
  void progress(const std::string& line) const;
  void end_progress() const;
  // summary.json, written atomically; adds "command" and "program_version".
  void write_summary(nlohmann::json summary);

 private:
  std::filesystem::path dir_;
  std::string command_;
  std::ofstream log_;
  LogStart log_start_;
  bool terminal_;
};

// "amorphous (crystal-like fraction 0.021, psi6)": the structure of a
// summary's packing (measure/structure.h), as the commands print it.
std::string structure_line(const nlohmann::json& summary);

}  // namespace granpack::cli

// Writes a file so that readers never see a partial one: the writer fills
// a temporary file beside the target, which is renamed over the target
// only once it is complete (docs/robustness.md "Checkpoints"). If the writer
// throws, the temporary file is removed and the target is left as it was.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace granpack::io {

void write_atomically(const std::filesystem::path& target, const std::function<void(const std::string& temporary)>& writer);

// Text files (JSON, CSV) through the same mechanism.
void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// A new, empty folder <system temporary folder>/<prefix>-XXXXXX (mkdtemp),
// for a caller that names none; it is kept.
std::filesystem::path fresh_temporary_folder(const std::string& prefix);

}  // namespace granpack::io

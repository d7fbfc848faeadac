#include "io/atomic_write.h"

#include <fmt/format.h>
#include <unistd.h>

#include <fstream>

#include "core/error.h"

namespace granpack::io {

void write_atomically(const std::filesystem::path& target, const std::function<void(const std::string& temporary)>& writer) {
  const std::filesystem::path temporary = target.string() + fmt::format(".tmp-{}", ::getpid());
  try {
    writer(temporary.string());
    std::filesystem::rename(temporary, target);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& target, const std::string& text) {
  write_atomically(target, [&](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw InputError(fmt::format("{}: cannot write", target.string()));
  });
}

std::filesystem::path fresh_temporary_folder(const std::string& prefix) {
  std::string name = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (mkdtemp(name.data()) == nullptr)
    throw std::runtime_error(fmt::format("cannot create a temporary folder {}", name));
  return name;
}

}  // namespace granpack::io

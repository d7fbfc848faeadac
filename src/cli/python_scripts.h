// The Python scripts the commands run to draw their figures (python/*.py:
// figures.py, plot_sound.py, plot_modes.py, render_chains.py): those of
// the source tree this binary was built from, or, for an installed package
// (python/granpack/_command.py sets GRANPACK_SCRIPTS_DIR), the copies it
// ships in granpack/scripts.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace granpack::cli {

inline std::filesystem::path python_script(const std::string& name) {
  const char* installed = std::getenv("GRANPACK_SCRIPTS_DIR");
  const std::filesystem::path dir = installed && *installed ? std::filesystem::path(installed)
                                                            : std::filesystem::path(GRANPACK_SOURCE_DIR) / "python";
  return dir / name;
}

}  // namespace granpack::cli

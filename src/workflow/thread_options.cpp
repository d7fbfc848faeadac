#include "workflow/thread_options.h"

#include <fmt/format.h>
#include <omp.h>

#include <cstdlib>

#include "core/error.h"

namespace granpack {

ThreadPolicy parse_thread_policy(const std::string& text, const std::string& key) {
  if (text == "auto") return ThreadPolicy{0, true};
  const int cores = omp_get_num_procs();
  std::size_t used = 0;
  int count = 0;
  try {
    count = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || used == 0)
    throw InputError(fmt::format("{} {}: must be auto or a thread count from 1 to {}", key, text, cores));
  if (count < 1 || count > cores)
    throw InputError(fmt::format("{} {}: must be auto or a thread count from 1 to {} (the cores this process may use; "
                                 "more threads than cores only slow the step loops down)",
                                 key, text, cores));
  return ThreadPolicy{count, false};
}

ThreadPolicy default_thread_policy() {
  const char* env = std::getenv("OMP_NUM_THREADS");
  if (env != nullptr && *env != '\0') return ThreadPolicy{0, false};
  return ThreadPolicy{0, true};
}

}  // namespace granpack

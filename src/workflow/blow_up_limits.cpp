#include "workflow/blow_up_limits.h"

#include <fmt/format.h>

#include <cstdlib>

#include "core/error.h"
#include "workflow/option_names.h"

namespace granpack {

BlowUpLimits blow_up_limits(double max_overlap) {
  if (!(max_overlap > 0.0))
    throw InputError(fmt::format("{}: must be > 0 (a fraction of the smaller radius)", option_value("max-overlap", max_overlap)));
  BlowUpLimits l;
  l.max_overlap_ratio = max_overlap;
  if (const char* kill = std::getenv("GRANPACK_TEST_KILL_AT_STEP")) l.kill_at_step = std::strtoull(kill, nullptr, 10);
  return l;
}

}  // namespace granpack

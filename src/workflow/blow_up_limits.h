// The blow-up detection a run asks for (dynamics/step_monitor.h), from what
// the commands call --max-overlap (Python: max_overlap), validated here,
// naming the option; and the test hook GRANPACK_TEST_KILL_AT_STEP
// (docs/robustness.md).
#pragma once

#include "dynamics/step_monitor.h"

namespace granpack {

BlowUpLimits blow_up_limits(double max_overlap);

}  // namespace granpack

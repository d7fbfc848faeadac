// The thread policy of the step loops (dynamics/thread_governor.h) as the
// commands' --threads and Python's set_threads give it, and the policy a
// process starts with.
#pragma once

#include <string>

#include "dynamics/thread_governor.h"

namespace granpack {

// "auto" (adaptive, up to the machine's cores or OMP_NUM_THREADS) or a
// count from 1 to the number of cores; throws InputError naming `key`.
ThreadPolicy parse_thread_policy(const std::string& text, const std::string& key);
// The policy when none is given: a fixed count where OMP_NUM_THREADS is set
// (a sweep's workers run with 1), else "auto".
ThreadPolicy default_thread_policy();

}  // namespace granpack

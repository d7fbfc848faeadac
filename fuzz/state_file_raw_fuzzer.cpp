// libFuzzer target: packing.h5 as raw bytes into io::read_state_file.
// Mostly exercises HDF5's own parser (not our code); crashes inside libhdf5
// are reported to docs/robustness-input.md, not fixed here. The
// structure-aware state_file_fuzzer is the one that tests our reader.
#include <cstdint>

#include "core/error.h"
#include "fuzz_input_file.h"
#include "io/state_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static granpack::fuzz::InputFile file("packing.h5");
  try {
    granpack::io::read_state_file(file.hold(data, size));
  } catch (const granpack::InputError&) {
  }
  return 0;
}

// libFuzzer target: packing.h5 as raw bytes into io::read_state_file,
// seeded with a 3-grain file. Most mutations die in HDF5's own checks (not
// our code; a crash inside libhdf5 would be reported, not fixed here), but
// bit flips in the stored values reach our reader too. The structure-aware
// state_file_fuzzer is the one aimed at our checks.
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

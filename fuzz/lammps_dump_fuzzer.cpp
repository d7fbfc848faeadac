// libFuzzer target: a LAMMPS dump (packing_text_target.h).
#include "packing_text_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static granpack::fuzz::InputFile file("packing.dump");
  return granpack::fuzz::load_packing_text(file, data, size);
}

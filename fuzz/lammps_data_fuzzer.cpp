// libFuzzer target: a LAMMPS data file of atom_style sphere, named
// packing.data so that the data-file reader opens it (packing_text_target.h).
#include "packing_text_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static granpack::fuzz::InputFile file("packing.data");
  return granpack::fuzz::load_packing_text(file, data, size);
}

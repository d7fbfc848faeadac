// libFuzzer target: a LAMMPS data file (atom_style sphere), opened as
// `granpack forces --in packing.data` opens it (io/packing_input.h: the
// data-file reader, masses, the System's checks), in 3D and in 2D mode.
// InputError is the expected rejection; any other exception, a crash, a
// leak or a hang is a bug.
#include <cstdint>

#include "core/error.h"
#include "fuzz_input_file.h"
#include "io/packing_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static granpack::fuzz::InputFile file("packing.data");
  const std::string& path = file.hold(data, size);
  for (int dim : {3, 2}) {
    granpack::io::PackingModel model;
    model.law = granpack::ContactLaw::from_material(model.material);
    model.dump_dim = dim;
    try {
      granpack::io::load_packing(path, model);
    } catch (const granpack::InputError&) {
    }
  }
  return 0;
}

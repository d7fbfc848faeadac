// The body of the text-packing targets (LAMMPS dump, LAMMPS data file): the
// fuzz input as a file of the given name, opened as `granpack forces --in`
// opens it (io/packing_input.h: the reader, masses, the System's checks),
// in 3D and in 2D mode. InputError is the expected rejection; any other
// exception, a crash, a leak or a hang is a bug.
#pragma once

#include <cstdint>

#include "core/error.h"
#include "fuzz_input_file.h"
#include "io/packing_input.h"

namespace granpack::fuzz {

inline int load_packing_text(InputFile& file, const std::uint8_t* data, std::size_t size) {
  const std::string& path = file.hold(data, size);
  for (int dim : {3, 2}) {
    io::PackingModel model;
    model.law = ContactLaw::from_material(model.material);
    model.dump_dim = dim;
    try {
      io::load_packing(path, model);
    } catch (const InputError&) {
    }
  }
  return 0;
}

}  // namespace granpack::fuzz

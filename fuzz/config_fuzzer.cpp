// libFuzzer target: a TOML configuration, read as the commands read it
// (cli/model_options.cpp: file -> material, contact law, grains, dynamics,
// then the unknown-key check). InputError is the expected rejection; any
// other exception, a crash, a leak or a hang is a bug.
#include <cstdint>

#include "core/error.h"
#include "fuzz_input_file.h"
#include "io/config.h"
#include "io/model_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static granpack::fuzz::InputFile file("config.toml");
  try {
    auto config = granpack::io::ConfigReader::from_file(file.hold(data, size));
    const granpack::Material material = granpack::io::read_material(config);
    granpack::io::read_contact_law(config, material);
    granpack::io::read_size_distribution(config, granpack::SizeDistribution{});
    granpack::io::read_dynamics(config);
    config.finish();
  } catch (const granpack::InputError&) {
  }
  return 0;
}

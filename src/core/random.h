// Seeded random numbers with a portable mapping to doubles, so that the same
// seed gives the same gas on every platform. The engine state is saved in
// packing.h5 (docs/cli.md "Files") as its textual representation.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace granpack {

class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box–Muller (portable, unlike std::normal_distribution).
  double normal();
  std::uint64_t next() { return engine_(); }

  std::string serialize() const;
  void deserialize(const std::string& text);  // throws InputError

 private:
  std::mt19937_64 engine_;
};

}  // namespace granpack

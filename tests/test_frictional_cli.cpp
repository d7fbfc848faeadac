// A packing held by friction through `modes` and `sound` (interface;
// docs/linear_response.md "Frictional packings", docs/modes.md,
// docs/sound.md): both take its own springs by default. The sample: a
// frictional packing at 1 MPa in a 15 x 1 x 1 cell (N = 2200, the length
// sound asks for at its default wavelength), prepared here in about 2 s.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace granpack {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct FrictionalCli : ::testing::Test {
  static fs::path dir, packing;
  static void SetUpTestSuite() {
    dir = testing::scratch_dir("frictional_cli");
    const auto r = testing::run_granpack(
        "prepare --N 2200 --aspect 15,1,1 --p 1e6 --friction on --seed 1 --out '" + (dir / "prep").string() + "'", dir);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    packing = dir / "prep" / "packing.h5";
  }
  static json summary(const fs::path& out) { return json::parse(std::ifstream(out / "summary.json")); }
};
fs::path FrictionalCli::dir, FrictionalCli::packing;

TEST_F(FrictionalCli, ModesUseItsOwnSpringsAndNameTheStruts) {
  // The symmetric part of the own tangent (antisymmetry measured 1.1e-4);
  // every grain on two contacts is a strut whose roll is one soft mode
  // (measured 34 struts, 34 such modes, all below zero or within the zero
  // tolerance: struts in compression).
  const fs::path out = dir / "modes";
  const auto r = testing::run_granpack("modes --in '" + packing.string() + "' --no-plots --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  EXPECT_EQ(s["springs"], "own");
  EXPECT_TRUE(s["converged"].get<bool>());
  EXPECT_GT(s["stiffness_antisymmetry"].get<double>(), 1e-5);
  EXPECT_LT(s["stiffness_antisymmetry"].get<double>(), 1e-3);
  ASSERT_GT(s["struts_kept"].get<int>(), 0);
  EXPECT_EQ(s["strut_modes"], s["struts_kept"]);
}

TEST_F(FrictionalCli, SoundPredictsItsPulsesWithItsOwnSprings) {
  // The pulse keeps the stored tangential forces (mu_f raised: nothing
  // slides), and so does its prediction. Measured here: the peak speeds
  // 4.5 % (longitudinal) and 4.2 % (transverse) below the along-pulse
  // prediction; on a 48 x 1 x 1 sample at 12 d, 2.8 % and 2.9 % below
  // (docs/sound.md). Bound: within 7 %.
  const fs::path out = dir / "sound";
  const auto r = testing::run_granpack("sound --in '" + packing.string() + "' --out '" + out.string() + "'", dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json s = summary(out);
  EXPECT_EQ(s["springs"], "own");
  ASSERT_EQ(s["pulses"].size(), 2u);
  for (const json& pulse : s["pulses"]) EXPECT_NEAR(pulse["peak_over_predicted_along"].get<double>(), 1.0, 0.07) << pulse.dump();
}

}  // namespace
}  // namespace granpack

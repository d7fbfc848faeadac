// The reference packings of tests/data (README.md there): small jammed
// packings, 3D and 2D, frictionless and frictional, stored with what
// `granpack forces` and `granpack moduli` measured on them. Today's code
// must measure the same on the same stored states:
//   - every grain's state is read back, and the static measurements
//     (stress, p, phi, phi_nr, Z, Z_nr, the torque ratio) match forces.json;
//   - the linear response's B (and C) matches moduli.json: frictionless
//     with fresh springs at alpha 0 and 1; frictional with its own springs
//     (B only: no energy, so no C), and B with its mobilised contacts
//     sliding.
// They are regression references: a change that moves these numbers must
// say why and regenerate them (tests/data/regenerate.sh). Tolerances: the
// same arithmetic on the same inputs gives the same numbers up to the
// order of sums (threads, library versions): 1e-12 relative on the
// measurements, 1e-9 of the largest entry on the tensors (a factorisation
// and a solve; the references' relative residuals are ~1e-15, 3e-12 for
// the frictional LU).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/integrator.h"
#include "io/state_file.h"
#include "measure/packing_measures.h"
#include "response/linear_response.h"

using namespace granpack;
using nlohmann::json;

namespace {

const std::string kData = GRANPACK_TEST_DATA;

json read_json(const std::string& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in.good()) << file;
  return json::parse(in);
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

class ReferencePacking : public ::testing::TestWithParam<std::string> {};

TEST_P(ReferencePacking, StaticMeasurementsAreUnchanged) {
  const std::string dir = kData + "/" + GetParam();
  io::LoadedState state = io::read_state_file(dir + "/packing.h5");
  prime_forces(state.system);
  const PackingMeasures m = measure_packing(state.system);
  const json ref = read_json(dir + "/forces.json");
  EXPECT_EQ(state.system.dim(), ref.at("dim").get<int>());
  EXPECT_EQ(m.coordination.contacts, ref.at("contacts").get<std::size_t>());
  EXPECT_LT(relative(m.pressure, ref.at("p")), 1e-12);
  EXPECT_LT(relative(m.packing_fraction, ref.at("phi")), 1e-12);
  EXPECT_LT(relative(m.packing_fraction_nonrattler, ref.at("phi_nonrattler")), 1e-12);
  EXPECT_LT(relative(m.coordination.Z, ref.at("Z")), 1e-12);
  EXPECT_LT(relative(m.coordination.Z_nonrattler, ref.at("Z_nonrattler")), 1e-12);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(m.stress(r, c), ref.at("stress").at(r).at(c).get<double>(), 1e-12 * std::abs(m.pressure)) << r << c;
  // Frictional: the torque ratio comes from the stored tangential history.
  if (ref.at("torque_ratio").get<double>() > 0.0) {
    EXPECT_LT(relative(m.torque_ratio, ref.at("torque_ratio")), 1e-9);
  }
}

TEST_P(ReferencePacking, LinearResponseIsUnchanged) {
  const std::string dir = kData + "/" + GetParam();
  const json ref = read_json(dir + "/moduli.json");
  io::LoadedState state = io::read_state_file(dir + "/packing.h5");
  prime_forces(state.system);
  const bool own = ref.at("springs") == "own";
  for (const auto& [key, lin] : ref.at("linear").items()) {
    LinearResponseOptions o;
    o.alpha = lin.at("alpha").get<double>();
    if (own) o.springs = Springs::own;
    const LinearResponse r = linear_response(state.system, o);
    ASSERT_TRUE(r.ok()) << r.message;
    std::vector<std::pair<const char*, const json*>> tensors{{"B", &lin.at("B")}};
    if (own)
      tensors.emplace_back("B_sliding", &lin.at("sliding").at("B"));
    else
      tensors.emplace_back("C", &lin.at("C"));
    for (const auto& [name, stored] : tensors) {
      const VoigtMatrix& tensor = std::string(name) == "B" ? r.B : std::string(name) == "C" ? r.C : r.B_sliding;
      const double scale = tensor.cwiseAbs().maxCoeff();
      for (int i = 0; i < tensor.rows(); ++i)
        for (int j = 0; j < tensor.cols(); ++j)
          EXPECT_NEAR(tensor(i, j), stored->at(i).at(j).get<double>(), 1e-9 * scale)
              << GetParam() << " alpha " << key << " " << name << "(" << i << ", " << j << ")";
    }
    EXPECT_LT(relative(r.B_moduli.bulk, lin.at("K")), 1e-9);
    EXPECT_LT(relative(r.B_moduli.shear, lin.at("mu")), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(TestsData, ReferencePacking,
                         ::testing::Values("3d_frictionless", "2d_frictionless", "3d_frictional", "2d_frictional"));

}  // namespace

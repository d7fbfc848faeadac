// Bad input: negative p, phi outside (0, 1), Z <= 0, nu_g outside
// (-1, 0.5) throw InputError whose message names the parameter, its value
// and the allowed range (the CLI turns it into exit 2).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/error.h"
#include "theory/emt.h"
#include "theory/gap_emt.h"
#include "theory/scema.h"
#include "theory/single_particle.h"

using namespace granpack;
using namespace granpack::theory;

namespace {

// The message thrown by f, or "" if it threw nothing / something else.
std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (...) {
    return "other exception";
  }
  return "";
}

void expect_names(const std::function<void()>& f, const std::string& name_value, const std::string& range) {
  const std::string msg = input_error(f);
  EXPECT_NE(msg.find(name_value), std::string::npos) << "message: '" << msg << "'";
  EXPECT_NE(msg.find(range), std::string::npos) << "message: '" << msg << "'";
}

}  // namespace

TEST(TheoryInputs, EmtNamesTheParameter) {
  const Material glass;
  expect_names([&] { emt_3d(glass, {-1.0, 0.64, 6.0, 1.0}); }, "p = -1", ">= 0");
  expect_names([&] { emt_3d(glass, {1e5, 1.2, 6.0, 1.0}); }, "phi = 1.2", "(0, 1)");
  expect_names([&] { emt_3d(glass, {1e5, 0.0, 6.0, 1.0}); }, "phi = 0", "(0, 1)");
  expect_names([&] { emt_3d(glass, {1e5, 0.64, 0.0, 1.0}); }, "Z = 0", "> 0");
  expect_names([&] { emt_3d(glass, {1e5, 0.64, -2.0, 1.0}); }, "Z = -2", "> 0");
  expect_names([&] { emt_3d(glass, {1e5, 0.64, 6.0, -0.5}); }, "alpha = -0.5", ">= 0");
  Material bad;
  bad.poisson = 0.5;
  expect_names([&] { emt_3d(bad, {1e5, 0.64, 6.0, 1.0}); }, "nu_g = 0.5", "(-1, 0.5)");
  bad.poisson = -1.0;
  expect_names([&] { emt_2d(bad, {1e5, 0.64, 6.0, 1.0}, 1e-4); }, "nu_g = -1", "(-1, 0.5)");
  expect_names([] { emt_k_over_mu_3d(0.7); }, "nu_g = 0.7", "(-1, 0.5)");
}

TEST(TheoryInputs, OtherTheoriesNameTheParameter) {
  const Material glass;
  expect_names([&] { gap_bulk(glass, {6.0, 0.0, 0.64, 1.0, {}}, 1e-4); }, "eps = 0.0001", "< 0");
  expect_names([&] { gap_strain_at_pressure(glass, {0.0, 0.0, 0.64, 1.0, {}}, 1e5); }, "Z_c = 0", "> 0");
  expect_names([&] { scema_at_pressure(glass, {{6.0, 1.0}}, 1.5, 1.0, 1e5); }, "phi = 1.5", "(0, 1)");
  expect_names([&] { scema_at_pressure(glass, {{6.0, 1.0}}, 0.64, 1.0, -3.0); }, "p = -3", "> 0");
  expect_names([&] { scema_at_pressure(glass, {{-6.0, 1.0}}, 0.64, 1.0, 1e5); }, "Z[0] = -6", "> 0");
  expect_names([&] { emt_overlap(glass, 1e5, 0.64, 0.0, 1e-4); }, "Z = 0", "> 0");
}

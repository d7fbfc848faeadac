// Neighbour list against brute force: exactly the same
// contact set for random configurations in cells sheared up to tilt 0.5, in
// 2D and 3D, also after the grains and the cell have moved as long as the
// list says it is still valid.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "core/error.h"
#include "core/random.h"
#include "neighbor/verlet_list.h"

using namespace granpack;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

// The pairs closer than R_i + R_j + extra, for each extra, from one pass
// over all pairs (the minimum image is the cost: under the sanitizers this
// test took 107 s when it made a pass per extra).
std::vector<PairSet> brute_pairs(const Cell& cell, const std::vector<Vec3>& x, const std::vector<double>& R,
                                 const std::vector<double>& extras) {
  std::vector<PairSet> out(extras.size());
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j = i + 1; j < x.size(); ++j) {
      const double d2 = cell.minimum_image(x[j] - x[i]).squaredNorm();
      for (std::size_t k = 0; k < extras.size(); ++k) {
        const double reach = R[i] + R[j] + extras[k];
        if (d2 < reach * reach) out[k].insert({i, j});
      }
    }
  return out;
}

PairSet listed_pairs(const Cell& cell, const VerletList& list, const std::vector<Vec3>& x, const std::vector<double>& R,
                     double extra) {
  PairSet out;
  const PairList& pl = list.pairs();
  for (std::uint32_t i = 0; i < x.size(); ++i)
    for (std::uint32_t p = pl.row_begin[i]; p < pl.row_begin[i + 1]; ++p) {
      const std::uint32_t j = pl.partner[p];
      const Vec3 d = x[j] - x[i] + cell.image_shift(unpack_image(pl.image[p]));
      const double reach = R[i] + R[j] + extra;
      if (d.squaredNorm() < reach * reach) {
        EXPECT_TRUE(out.insert({std::min(i, j), std::max(i, j)}).second) << "pair listed twice";
      }
    }
  return out;
}

struct Config {
  Cell cell;
  std::vector<Vec3> x;
  std::vector<double> R;
};

Config random_config(int dim, double tilt, std::size_t n, std::uint64_t seed) {
  Random rng(seed);
  std::vector<double> R(n);
  for (auto& r : R) r = rng.uniform(0.8e-4, 1.2e-4);
  const double side = dim == 3 ? 2.4e-3 : 4.0e-3;
  Mat3 H = Mat3::Identity() * side;
  H(0, 1) = tilt * side;
  if (dim == 3) {
    H(0, 2) = 0.3 * tilt * side;
    H(1, 2) = -0.2 * tilt * side;
  } else {
    H(2, 2) = 1.0;
  }
  Cell cell(dim, H);
  std::vector<Vec3> x(n);
  for (auto& p : x) p = cell.cartesian(Vec3(rng.uniform(), rng.uniform(), dim == 3 ? rng.uniform() : 0.0));
  return {cell, x, R};
}

std::vector<Vec3> reduced_of(const Cell& cell, const std::vector<Vec3>& x) {
  std::vector<Vec3> s(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) s[i] = cell.reduced(x[i]);
  return s;
}

}  // namespace

// One configuration per tilt, each from its own seed (two seeds per tilt
// doubled the sanitizer run for no case the other tilts miss).
TEST(VerletList, ContactSetMatchesBruteForce) {
  for (int dim : {2, 3})
    for (const auto& [tilt, seed] : {std::pair{0.0, 1u}, std::pair{0.25, 2u}, std::pair{0.5, 3u}, std::pair{-0.5, 4u}}) {
        Config c = random_config(dim, tilt, dim == 3 ? 1000 : 700, seed);
        const double skin = 0.2e-4;
        VerletList list(skin);
        list.build(c.cell, reduced_of(c.cell, c.x), c.R, 1);
        const std::vector<PairSet> brute = brute_pairs(c.cell, c.x, c.R, {0.0, skin});
        EXPECT_EQ(listed_pairs(c.cell, list, c.x, c.R, 0.0), brute[0]) << "contacts, dim " << dim << " tilt " << tilt;
        EXPECT_EQ(listed_pairs(c.cell, list, c.x, c.R, skin), brute[1]) << "skin shell, dim " << dim << " tilt " << tilt;
      }
}

// The list is compared with brute force every kCheckEvery steps and at the
// last step it still called valid, where the grains have moved furthest
// since the build (a brute-force pass at every step took 100 s of
// `make check` under the sanitizers).
TEST(VerletList, StaysCompleteUntilItAsksForARebuild) {
  constexpr int kCheckEvery = 10;
  for (int dim : {2, 3}) {
    Config c = random_config(dim, 0.3, dim == 3 ? 500 : 400, 11);
    const double skin = 0.2e-4;
    VerletList list(skin);
    list.build(c.cell, reduced_of(c.cell, c.x), c.R, 1);
    Random rng(5);
    Mat3 de = Mat3::Zero();
    de(0, 1) = de(1, 0) = 2e-3;  // simple shear increments
    de(0, 0) = -1e-3;
    int valid_steps = 0;
    Config last_valid = c;
    for (int step = 0; step < 200; ++step) {
      for (auto& p : c.x) {
        p += 1e-7 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), dim == 3 ? rng.uniform(-1, 1) : 0.0);
        p = (Mat3::Identity() + de) * p;
      }
      c.cell.deform(de);
      if (list.needs_rebuild(c.cell, c.x, 1)) break;
      ++valid_steps;
      last_valid = c;
      if (step % kCheckEvery == 0) {
        EXPECT_EQ(listed_pairs(c.cell, list, c.x, c.R, 0.0), brute_pairs(c.cell, c.x, c.R, {0.0})[0]) << "step " << step;
      }
    }
    EXPECT_GT(valid_steps, kCheckEvery) << "the list should stay valid for several checks";
    EXPECT_LT(valid_steps, 200) << "the list should eventually ask for a rebuild";
    EXPECT_EQ(listed_pairs(last_valid.cell, list, last_valid.x, last_valid.R, 0.0),
              brute_pairs(last_valid.cell, last_valid.x, last_valid.R, {0.0})[0])
        << "the last valid step, " << valid_steps;
  }
}

TEST(VerletList, RejectsCellsNarrowerThanTwoCutoffs) {
  Cell cell = Cell::cube(3, 3e-4);
  std::vector<Vec3> s{Vec3(0.1, 0.1, 0.1), Vec3(0.6, 0.6, 0.6)};
  VerletList list(1e-5);
  EXPECT_THROW(list.build(cell, s, {1e-4, 1e-4}, 1), InputError);
}

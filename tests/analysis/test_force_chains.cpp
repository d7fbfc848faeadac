// Maximum-force paths (measure/force_chains.h) on hand-built configurations:
// a loaded periodic column of touching spheres is found as exactly that
// column, past side contacts that are weaker or lead upwards; a column with
// a gap spans nothing; paths are connected contact by contact.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "measure/force_chains.h"
#include "test_support.h"

namespace granpack {
namespace {

constexpr double kR = 1e-4;         // m
constexpr int kColumn = 6;          // grains in the column
constexpr double kOverlap = 1e-6;   // full overlap of column neighbours [m]

struct Built {
  System system;
  std::vector<Index> column_ids;  // top to bottom
};

// Column along z at (x0, y0), spacing 2R - overlap, period = the cell
// height. Side grains (ids 100, 101) touch column grains 2 and 3: one
// slightly below with a tenth of the overlap (a weaker downward contact),
// one slightly above with twice the overlap (stronger, but upwards).
// With `gap` the column is broken between grains 1 and 2.
Built build(bool gap) {
  const double spacing = 2.0 * kR - kOverlap;
  const double Lz = kColumn * spacing + (gap ? 0.1 * kR : 0.0);
  const double Lx = 12.0 * kR;
  Particles p;
  p.resize(kColumn + 2);
  std::vector<Index> column;
  for (int k = 0; k < kColumn; ++k) {
    p.id[k] = k + 1;
    p.radius[k] = kR;
    // The gap (a tenth of R) opens between grains 1 and 2.
    p.position[k] = Vec3(0.5 * Lx, 0.5 * Lx, (k + 0.5) * spacing + (gap && k >= 2 ? 0.1 * kR : 0.0));
  }
  for (int k = kColumn - 1; k >= 0; --k) column.push_back(k + 1);
  auto side = [&](int slot, Index id, int on, double overlap, double angle) {
    const double d = 2.0 * kR - overlap;
    p.id[slot] = id;
    p.radius[slot] = kR;
    p.position[slot] = p.position[on] + d * Vec3(std::cos(angle), 0.0, std::sin(angle));
  };
  side(kColumn, 100, 2, 0.1 * kOverlap, -0.17);  // ~10 degrees below
  side(kColumn + 1, 101, 3, 2.0 * kOverlap, 0.17);  // ~10 degrees above
  p.assign_mass(Material{});
  Mat3 H = Mat3::Zero();
  H.diagonal() << Lx, Lx, Lz;
  System s(Cell(3, H), std::move(p), ContactLaw::frictionless(Material{}), 0.1 * kR);
  s.rebuild_neighbors();
  return {std::move(s), column};
}

std::vector<Index> ids(const System& s, const ForceChain& c) {
  std::vector<Index> out;
  for (auto g : c.grains) out.push_back(s.particles().id[g]);
  return out;
}

// Every step is one contact between consecutive grains and goes down; the
// path starts in the top layer and ends in the bottom one.
void expect_connected_and_spanning(const System& s, const std::vector<ContactRecord>& contacts, const ForceChains& fc) {
  for (const ForceChain& c : fc.spanning) {
    ASSERT_EQ(c.grains.size(), c.contacts.size() + 1);
    const Vec3 start = s.cell().wrap(s.particles().position[c.grains.front()]);
    const double s0 = s.cell().reduced(start)(fc.axis);
    EXPECT_GE(s0, 1.0 - fc.layer_thickness);
    const std::vector<Vec3> x = chain_positions(s, contacts, c);
    for (std::size_t k = 0; k < c.contacts.size(); ++k) {
      const ContactRecord& r = contacts[c.contacts[k]];
      const bool forward = r.i == c.grains[k] && r.j == c.grains[k + 1];
      const bool backward = r.j == c.grains[k] && r.i == c.grains[k + 1];
      EXPECT_TRUE(forward || backward) << "contact " << k << " does not join grains " << k << " and " << k + 1;
      if (k > 0) {
        EXPECT_GT(c.descent[k], c.descent[k - 1]);
      }
      // The unwrapped end of each link is the partner's periodic image.
      const Vec3 d = s.cell().minimum_image(x[k + 1] - s.particles().position[c.grains[k + 1]]);
      EXPECT_LT(d.norm(), 1e-12 * s.cell().min_perpendicular_width());
    }
    EXPECT_LT(s0 - c.descent.back(), fc.layer_thickness);  // reached the bottom layer
  }
}

TEST(ForceChains, LoadedColumnIsExactlyTheColumn) {
  const Built b = build(false);
  const auto contacts = contact_records(b.system);
  ASSERT_EQ(contacts.size(), static_cast<std::size_t>(kColumn + 2));  // column (periodic) + two side contacts
  const ForceChains fc = force_chains(b.system, contacts, {2, 0.0});
  EXPECT_EQ(fc.started, 1u);  // only the column's top grain lies in the top layer
  ASSERT_EQ(fc.spanning.size(), 1u);
  EXPECT_EQ(ids(b.system, fc.spanning[0]), b.column_ids);
  expect_connected_and_spanning(b.system, contacts, fc);
}

TEST(ForceChains, BrokenColumnDoesNotSpan) {
  const Built b = build(true);
  const auto contacts = contact_records(b.system);
  const ForceChains fc = force_chains(b.system, contacts, {2, 0.0});
  EXPECT_EQ(fc.started, 1u);
  // The path goes down to grain 2, then to the side grain below it, which
  // has no downward contact.
  EXPECT_TRUE(fc.spanning.empty());
}

TEST(ForceChains, SidewaysAxisFindsNoColumn) {
  const Built b = build(false);
  const auto contacts = contact_records(b.system);
  EXPECT_TRUE(force_chains(b.system, contacts, {0, 0.0}).spanning.empty());
}

TEST(ForceChains, BadAxisIsRefused) {
  const Built b = build(false);
  const auto contacts = contact_records(b.system);
  EXPECT_THROW(force_chains(b.system, contacts, {3, 0.0}), InputError);
  EXPECT_THROW(force_chains(b.system, contacts, {-1, 0.0}), InputError);
}

}  // namespace
}  // namespace granpack

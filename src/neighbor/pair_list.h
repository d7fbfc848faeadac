// Half neighbour list in compressed-row form: every pair once, stored in
// the row of its lower index i, with the periodic image of j. Pairs of row i
// are [row_begin[i], row_begin[i+1]). The transposed index lists, for every
// grain j, the pairs in which j is the partner, in increasing pair order;
// with it forces are gathered per grain in a fixed order, so results do not
// depend on the number of threads. owner[p] is the row i of pair p, so that
// a loop may run over the pairs of several rows at once (the vectorised
// frictionless pass, dynamics/contact_forces.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace granpack {

// Image n in {-1,0,1}^3 packed as (n0+1)*9 + (n1+1)*3 + (n2+1).
inline std::uint8_t pack_image(int n0, int n1, int n2) {
  return static_cast<std::uint8_t>((n0 + 1) * 9 + (n1 + 1) * 3 + (n2 + 1));
}
inline std::array<int, 3> unpack_image(std::uint8_t code) {
  return {code / 9 - 1, (code / 3) % 3 - 1, code % 3 - 1};
}
inline constexpr std::uint8_t kNoImage = 13;  // pack_image(0, 0, 0)

struct PairList {
  std::vector<std::uint32_t> row_begin;  // size N + 1
  std::vector<std::uint32_t> partner;    // j of each pair
  std::vector<std::uint8_t> image;       // periodic image of j
  std::vector<std::uint32_t> partner_begin;  // size N + 1
  std::vector<std::uint32_t> partner_pairs;  // pair indices, grouped by partner
  std::vector<std::uint32_t> owner;          // i of each pair

  std::size_t size() const { return partner.size(); }
  std::size_t grains() const { return row_begin.empty() ? 0 : row_begin.size() - 1; }
  // partner_begin, partner_pairs and owner from row_begin and partner.
  void build_transpose();
};

}  // namespace granpack

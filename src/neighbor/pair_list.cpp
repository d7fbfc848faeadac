#include "neighbor/pair_list.h"

namespace granpack {

void PairList::build_transpose() {
  const std::size_t n = grains();
  partner_begin.assign(n + 1, 0);
  for (std::uint32_t j : partner) ++partner_begin[j + 1];
  for (std::size_t k = 0; k < n; ++k) partner_begin[k + 1] += partner_begin[k];
  partner_pairs.resize(partner.size());
  std::vector<std::uint32_t> fill(partner_begin.begin(), partner_begin.end() - 1);
  for (std::uint32_t p = 0; p < partner.size(); ++p) partner_pairs[fill[partner[p]]++] = p;
  owner.resize(partner.size());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t p = row_begin[i]; p < row_begin[i + 1]; ++p) owner[p] = static_cast<std::uint32_t>(i);
}

}  // namespace granpack

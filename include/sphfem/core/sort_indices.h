#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace sphfem
{
/// Sorts distinct indices into increasing order. Indices that lie in a narrow range (a
/// neighbourhood in the particles' numbering) are marked in a bit set and read back in order,
/// which costs less than a comparison sort; `marks` is the bit set's storage, kept by the
/// caller from one call to the next.
inline void sort_distinct_indices(unsigned int* const begin,
                                  unsigned int* const end,
                                  std::vector<std::uint64_t>& marks)
{
  const std::size_t n = end - begin;
  if (n < 2)
    return;
  const auto [lowest, highest] = std::minmax_element(begin, end);
  const unsigned int first = *lowest, range = *highest - first + 1;
  if (range / 64 >= n)
  {
    std::sort(begin, end);
    return;
  }
  marks.assign(range / 64 + 1, 0);
  for (const unsigned int* index = begin; index != end; ++index)
    marks[(*index - first) / 64] |= std::uint64_t(1) << ((*index - first) % 64);
  unsigned int* out = begin;
  for (std::size_t word = 0; word < marks.size(); ++word)
    for (std::uint64_t bits = marks[word]; bits != 0; bits &= bits - 1)
      *out++ = first + 64 * word + __builtin_ctzll(bits);
}
} // namespace sphfem

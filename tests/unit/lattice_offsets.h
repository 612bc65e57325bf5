#pragma once

#include <deal.II/base/tensor.h>

#include <cmath>

namespace sphfem
{
/// Calls visit(r, |r|) for every nonzero offset r of the lattice of spacing 1 whose
/// coordinates are at most `reach` in magnitude: the neighbours a lattice sum runs over.
template <int dim, typename Visit>
void for_each_lattice_offset(const int reach, const Visit& visit)
{
  const int width = 2 * reach + 1;
  const int n_offsets = std::pow(width, dim);
  for (int index = 0; index < n_offsets; ++index)
  {
    dealii::Tensor<1, dim> r;
    for (int d = 0, rest = index; d < dim; ++d, rest /= width)
      r[d] = rest % width - reach;
    const double distance = r.norm();
    if (distance > 0.0)
      visit(r, distance);
  }
}
/// Calls visit(k dx) for every wave vector of a periodic lattice of N^dim particles, k dx =
/// 2 pi m / N with each m_d in 0 .. N - 1.
template <int dim, typename Visit>
void for_each_periodic_wave(const unsigned int N, const Visit& visit)
{
  const unsigned int n_waves = std::pow(N, dim);
  for (unsigned int index = 0; index < n_waves; ++index)
  {
    dealii::Tensor<1, dim> k;
    for (unsigned int d = 0, rest = index; d < dim; ++d, rest /= N)
      k[d] = 2 * M_PI * (rest % N) / N;
    visit(k);
  }
}
} // namespace sphfem

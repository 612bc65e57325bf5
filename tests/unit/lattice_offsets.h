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
} // namespace sphfem

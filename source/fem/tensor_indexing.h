#pragma once

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <array>

// Indexing of tensor-product spaces, the first direction fastest, shared by the spline files.
namespace sphfem::tensor_indexing
{
/// Multi-indices of a box of sizes `sizes`, the first direction fastest.
template <int dim>
std::array<unsigned int, dim> unflatten(unsigned int index,
                                        const std::array<unsigned int, dim>& sizes)
{
  std::array<unsigned int, dim> multi;
  for (unsigned int d = 0; d < dim; ++d)
  {
    multi[d] = index % sizes[d];
    index /= sizes[d];
  }
  return multi;
}

template <int dim>
unsigned int flatten(const std::array<unsigned int, dim>& multi,
                     const std::array<unsigned int, dim>& sizes)
{
  unsigned int index = 0;
  for (int d = dim - 1; d >= 0; --d)
    index = index * sizes[d] + multi[d];
  return index;
}

/// v along direction d: v_(.., i_d, ..) <- sum_j matrix(i_d, j) v_(.., j, ..).
template <int dim>
void apply_along(const unsigned int d,
                 const dealii::FullMatrix<double>& matrix,
                 const std::array<unsigned int, dim>& sizes,
                 dealii::Vector<double>& v)
{
  dealii::Vector<double> next(v.size());
  for (unsigned int k = 0; k < v.size(); ++k)
  {
    std::array<unsigned int, dim> multi = unflatten<dim>(k, sizes);
    const unsigned int row = multi[d];
    double sum = 0.0;
    for (unsigned int j = 0; j < sizes[d]; ++j)
    {
      multi[d] = j;
      sum += matrix(row, j) * v[flatten<dim>(multi, sizes)];
    }
    next[k] = sum;
  }
  v = next;
}

} // namespace sphfem::tensor_indexing

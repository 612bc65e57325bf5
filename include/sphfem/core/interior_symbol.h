#pragma once

#include <deal.II/base/tensor.h>

#include <vector>

namespace sphfem
{
/// A method whose interior equations are the same at every node of a uniform lattice or mesh:
/// what they do to a plane wave exp(i k . x) far from the boundary, the Fourier symbol
/// lambda_h(k) of -lap_h, lambda = (omega / c)^2 (formulas section 9). The dispersion study
/// asks a method for it.
template <int dim>
class InteriorSymbol
{
public:
  virtual ~InteriorSymbol() = default;

  /// lambda_h dx^2 at each wave vector, given as k dx, dx the method's nominal spacing; throws
  /// InputError naming why where the method has no single symbol.
  virtual std::vector<double>
  interior_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx) const = 0;
};
} // namespace sphfem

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

/// lambda dx^2 of a tensor-product discretisation from the symbols of its 1D factors (formulas
/// section 8): sum_d K(theta_d) prod_(e != d) M_K(theta_e) / prod_d M(theta_d), with K the 1D
/// stiffness, M_K the mass factors inside the stiffness and M the mass, at every theta = k dx.
template <int dim, typename Stiffness, typename StiffnessMass, typename Mass>
std::vector<double> tensor_product_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx,
                                          const Stiffness& stiffness,
                                          const StiffnessMass& stiffness_mass,
                                          const Mass& mass)
{
  std::vector<double> symbol;
  for (const auto& k : k_dx)
  {
    double lambda = 0.0, product = 1.0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      double term = stiffness(k[d]);
      for (unsigned int e = 0; e < dim; ++e)
        if (e != d)
          term *= stiffness_mass(k[e]);
      lambda += term;
      product *= mass(k[d]);
    }
    symbol.push_back(lambda / product);
  }
  return symbol;
}
} // namespace sphfem

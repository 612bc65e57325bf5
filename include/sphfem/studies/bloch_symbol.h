#pragma once

#include <deal.II/base/tensor.h>

#include <complex>
#include <string>
#include <vector>

namespace sphfem
{
template <int dim>
class Domain;
template <int dim>
class Method;

/// One branch of a solid's plane waves at a wave vector: lambda_h = (omega_h / c_S)^2 and
/// whether its displacement is along k ("P") or across it ("S").
struct BlochBranch
{
  std::string polarisation;
  std::complex<double> lambda;
};

/// The plane waves of a method's interior equations for a solid, taken from its own matrices:
/// the method's problem on the periodic unit box of the domain's equation, whose rows at one
/// node, summed with the phases e^(i k . r) of their nodes' offsets, give A(k) and B(k), and
/// the dim branches are the eigenvalues of B(k)^-1 A(k) (formulas section 14). `spacing` is
/// the nodes' dx, `branches[j]` those at k_dx[j] / dx, P first. InputError where the method's
/// nodes are not all alike (FE_Q(p), p > 1: optical branches) or it takes no periodic box.
template <int dim>
struct BlochSymbol
{
  double spacing = 0.0;
  std::vector<std::vector<BlochBranch>> branches;
};

template <int dim>
BlochSymbol<dim> elastic_bloch_symbol(const Method<dim>& method,
                                      const Domain<dim>& domain,
                                      const std::vector<dealii::Tensor<1, dim>>& k_dx);
} // namespace sphfem

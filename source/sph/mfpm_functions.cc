#include <sphfem/core/integer_power.h>
#include <sphfem/sph/mfpm_functions.h>

#include <array>
#include <cmath>

namespace sphfem
{
template <int dim>
void write_mfpm_even_functions(const Neighbourhood<dim>& nb,
                               Eigen::MatrixXd& psi,
                               const unsigned int kernel_row,
                               const unsigned int first_harmonic_row)
{
  for (unsigned int j = 0; j < nb.size(); ++j)
  {
    const double w = nb.value[j];
    psi(kernel_row, j) = w;
    std::array<double, dim> q;
    for (unsigned int k = 0; k < dim; ++k)
      q[k] = nb.r(j, k) / nb.h;
    unsigned int row = first_harmonic_row;
    for (unsigned int k = 0; k + 1 < dim; ++k)
      psi(row++, j) = (q[k] * q[k] - q[k + 1] * q[k + 1]) * w;
    for (unsigned int k = 0; k < dim; ++k)
      for (unsigned int l = k + 1; l < dim; ++l)
        psi(row++, j) = q[k] * q[l] * w;
  }
}

template <int dim>
void write_mfpm_third_order_odd_functions(const Neighbourhood<dim>& nb,
                                          Eigen::MatrixXd& psi,
                                          const unsigned int first_row)
{
  // The multi-indices of order 1, then those of order 3.
  static const std::vector<MultiIndex<dim>> alphas = [] {
    std::vector<MultiIndex<dim>> all = multi_indices_of_order<dim>(1);
    const std::vector<MultiIndex<dim>> third = multi_indices_of_order<dim>(3);
    all.insert(all.end(), third.begin(), third.end());
    return all;
  }();
  for (unsigned int j = 0; j < nb.size(); ++j)
  {
    const double q_norm = nb.distance[j] / nb.h;
    // Every function vanishes at the particle itself, where W'(0) = 0.
    if (!(q_norm > 0.0))
    {
      for (unsigned int row = 0; row < alphas.size(); ++row)
        psi(first_row + row, j) = 0.0;
      continue;
    }
    std::array<std::array<double, 4>, dim> power;
    for (unsigned int k = 0; k < dim; ++k)
    {
      const double q = nb.r(j, k) / nb.h;
      for (unsigned int a = 0; a < 4; ++a)
        power[k][a] = integer_power(q, a);
    }
    for (unsigned int row = 0; row < alphas.size(); ++row)
    {
      double monomial = power[0][alphas[row][0]];
      for (unsigned int k = 1; k < dim; ++k)
        monomial *= power[k][alphas[row][k]];
      psi(first_row + row, j) = nb.radial_first[j] * monomial / q_norm;
    }
  }
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template void write_mfpm_even_functions(const Neighbourhood<dim>&, Eigen::MatrixXd&,             \
                                          unsigned int, unsigned int);                             \
  template void write_mfpm_third_order_odd_functions(const Neighbourhood<dim>&, Eigen::MatrixXd&,  \
                                                     unsigned int);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

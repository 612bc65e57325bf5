#include <sphfem/core/integer_power.h>
#include <sphfem/sph/mfpm_functions.h>

#include <cmath>

namespace sphfem
{
template <int dim>
Eigen::MatrixXd mfpm_even_functions(const Neighbourhood<dim>& nb)
{
  Eigen::MatrixXd psi(n_symmetric(dim), nb.size());
  psi.row(0) = nb.value.transpose();
  const Eigen::Matrix<double, Eigen::Dynamic, dim> q = nb.r / nb.h;
  unsigned int row = 1;
  for (unsigned int k = 0; k + 1 < dim; ++k)
    psi.row(row++) =
        ((q.col(k).array().square() - q.col(k + 1).array().square()) * nb.value.array())
            .matrix()
            .transpose();
  for (unsigned int k = 0; k < dim; ++k)
    for (unsigned int l = k + 1; l < dim; ++l)
      psi.row(row++) =
          (q.col(k).array() * q.col(l).array() * nb.value.array()).matrix().transpose();
  return psi;
}

template <int dim>
Eigen::MatrixXd mfpm_third_order_odd_functions(const Neighbourhood<dim>& nb)
{
  static const std::vector<MultiIndex<dim>> first = multi_indices_of_order<dim>(1),
                                            third = multi_indices_of_order<dim>(3);
  Eigen::MatrixXd psi(first.size() + third.size(), nb.size());
  const Eigen::Matrix<double, Eigen::Dynamic, dim> q = nb.r / nb.h;
  for (unsigned int j = 0; j < nb.size(); ++j)
  {
    const double q_norm = nb.distance[j] / nb.h;
    unsigned int row = 0;
    for (const auto* alphas : {&first, &third})
      for (const auto& alpha : *alphas)
      {
        double monomial = 1.0;
        for (unsigned int k = 0; k < dim; ++k)
          monomial *= integer_power(q(j, k), alpha[k]);
        // Every function vanishes at the particle itself, where W'(0) = 0.
        psi(row++, j) = q_norm > 0.0 ? nb.radial_first[j] * monomial / q_norm : 0.0;
      }
  }
  return psi;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template Eigen::MatrixXd mfpm_even_functions(const Neighbourhood<dim>&);                         \
  template Eigen::MatrixXd mfpm_third_order_odd_functions(const Neighbourhood<dim>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

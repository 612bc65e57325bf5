#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
enum class ClassicalSecondDerivative
{
  iterated, ///< lap = div grad, sum_k G_k G_k (seed eq. 3.3 in 1D)
  direct    ///< lap A_i = sum_j (A_j - A_i) lap W_ij V_j
};

/// Rows of the classical gradient (seed eq. 3.2 in difference form, with the sign that
/// differentiates A = x_k to +1): grad A_i = -sum_j (A_j - A_i) grad W_ij V_j.
template <int dim>
Eigen::Matrix<double, dim, Eigen::Dynamic>
classical_gradient_rows(const Neighbourhood<dim>& neighbourhood);

/// Classical SPH: the gradient of seed eq. 3.2 and an iterated or direct Laplacian.
template <int dim>
ParticleOperators<dim> classical_sph_operators(const ParticleSet<dim>& particles,
                                               const Kernel& kernel,
                                               ClassicalSecondDerivative second_derivative);
} // namespace sphfem

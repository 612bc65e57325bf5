#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// The projection functions of the seed's {W, W'} carried to d dimensions (formulas section
/// 9), one row per function, values at the neighbours of `nb`.

/// Even: W, and W times the traceless quadratic harmonics of q = r / h (q_k^2 - q_(k+1)^2,
/// q_k q_l): d(d+1)/2 functions for the second derivatives, W alone on the bar.
template <int dim>
Eigen::MatrixXd mfpm_even_functions(const Neighbourhood<dim>& nb);

/// Odd, for the first and the third derivatives: W'(|r|) q^alpha / |q| for every multi-index
/// of order 1 (the d components of grad W) and 3, which on the bar are W' and q^2 W'.
template <int dim>
Eigen::MatrixXd mfpm_third_order_odd_functions(const Neighbourhood<dim>& nb);
} // namespace sphfem

#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// The projection functions of the seed's {W, W'} carried to d dimensions (formulas section
/// 9), one row per function, values at the neighbours of `nb`, written into rows of `psi`
/// (which has a column per neighbour): the kinds put them in the order of their moment systems.

/// Even: W, and W times the traceless quadratic harmonics of q = r / h (q_k^2 - q_(k+1)^2,
/// q_k q_l): d(d+1)/2 functions for the second derivatives, W alone on the bar. W goes into
/// row `kernel_row`, the harmonics into the rows from `first_harmonic_row` on.
template <int dim>
void write_mfpm_even_functions(const Neighbourhood<dim>& nb,
                               Eigen::MatrixXd& psi,
                               unsigned int kernel_row,
                               unsigned int first_harmonic_row);

/// Odd, for the first and the third derivatives: W'(|r|) q^alpha / |q| for every multi-index
/// of order 1 (the d components of grad W) and 3, which on the bar are W' and q^2 W'; into the
/// rows from `first_row` on.
template <int dim>
void write_mfpm_third_order_odd_functions(const Neighbourhood<dim>& nb,
                                          Eigen::MatrixXd& psi,
                                          unsigned int first_row);
} // namespace sphfem

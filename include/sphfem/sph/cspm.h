#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// The kernel function CSPM's second derivative is projected on.
enum class CspmSecondDerivativeKernel
{
  W,       ///< as in the seed's eq. 3.5
  W_second ///< W'' (lap W in 2D and 3D), as in Chen and Beraun's own paper
};

/// Corrected SPH: the Bonet-Lok gradient (Chen and Beraun's first derivative in 1D, seed
/// eq. 3.4) grad A_i = L_i sum_j (A_j - A_i) grad W_ij V_j, L_i = (sum_j grad W_ij r_ij^T
/// V_j)^-1, and the kernel-normalised Laplacian (seed eq. 3.5 in d dimensions, formulas
/// section 9) lap A_i = [sum_j (A_j - A_i) K_ij V_j - grad A_i . m1_i] / [0.5 sum_j |r_ij|^2
/// K_ij V_j / d], m1_i = sum_j r_ij K_ij V_j, K = W or W''.
template <int dim>
ParticleOperators<dim> cspm_operators(const ParticleSet<dim>& particles,
                                      const Kernel& kernel,
                                      CspmSecondDerivativeKernel second_derivative_kernel);
} // namespace sphfem

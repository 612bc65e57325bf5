#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
class Kernel;
struct ParticleSet;

/// The kernel function CSPM's second derivative is projected on.
enum class CspmSecondDerivativeKernel
{
  W,       ///< as in the seed's eq. 3.5
  W_second ///< W'', as in Chen and Beraun's own paper
};

/// Corrected SPH of Chen and Beraun (seed eqs. 3.4-3.5):
///   A'_i  = sum_j (A_j - A_i) W'_ij V_j / sum_j r_ij W'_ij V_j
///   A''_i = [sum_j (A_j - A_i) K_ij V_j - A'_i sum_j r_ij K_ij V_j] / [0.5 sum_j r_ij^2 K_ij V_j]
/// with K = W or W''.
ParticleOperators cspm_operators(const ParticleSet& particles,
                                 const Kernel& kernel,
                                 CspmSecondDerivativeKernel second_derivative_kernel);
} // namespace sphfem

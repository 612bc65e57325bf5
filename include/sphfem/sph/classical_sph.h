#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
class Kernel;
struct ParticleSet;

enum class ClassicalSecondDerivative
{
  iterated, ///< D2 = D1 D1 (seed eq. 3.3)
  direct    ///< A''_i = sum_j (A_j - A_i) W''_ij V_j
};

/// Row of the classical first derivative (seed eq. 3.2 in difference form, with the sign
/// that differentiates A = x to +1): A'_i = -sum_j (A_j - A_i) W'_ij V_j.
Eigen::VectorXd classical_first_derivative_row(const Neighbourhood& neighbourhood);

/// Classical SPH: D1 of seed eq. 3.2 and an iterated or direct D2.
ParticleOperators classical_sph_operators(const ParticleSet& particles,
                                          const Kernel& kernel,
                                          ClassicalSecondDerivative second_derivative);
} // namespace sphfem

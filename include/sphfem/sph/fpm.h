#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
class Kernel;
struct ParticleSet;

/// Finite particle method of Liu, Xie and Liu (2005) in its original form: the unknowns
/// (A_i, A'_i, A''_i) of the second-order Taylor expansion of A_j, projected on
/// (W, W', W''), one 3 x 3 solve per particle.
ParticleOperators fpm_operators(const ParticleSet& particles, const Kernel& kernel);
} // namespace sphfem

#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// Finite particle method of Liu, Xie and Liu (2005) in its original form: the unknowns
/// (A_i, grad A_i, hess A_i) of the second-order Taylor expansion of A_j, projected on
/// (W, grad W, hess W); one 3 x 3 solve per particle in 1D, 6 x 6 in 2D, 10 x 10 in 3D.
/// `with_hessian`: also the Hessian rows.
template <int dim>
ParticleOperators<dim>
fpm_operators(const ParticleSet<dim>& particles, const Kernel& kernel, bool with_hessian = false);
} // namespace sphfem

#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// The classical gradient with the Brookshaw / Morris Laplacian
/// lap A_i = -2 sum_j (A_j - A_i) W'(|r_ij|) / |r_ij| V_j (formulas section 9; in 1D the
/// A''_i of section 3).
template <int dim>
ParticleOperators<dim> brookshaw_operators(const ParticleSet<dim>& particles, const Kernel& kernel);
} // namespace sphfem

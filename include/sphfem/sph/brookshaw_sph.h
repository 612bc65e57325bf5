#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
class Kernel;
struct ParticleSet;

/// The classical first derivative with the Brookshaw / Morris Laplacian
/// A''_i = 2 sum_j (A_j - A_i) |dW/dr(|r_ij|)| / |r_ij| V_j (formulas section 3).
ParticleOperators brookshaw_operators(const ParticleSet& particles, const Kernel& kernel);
} // namespace sphfem

#pragma once

#include <sphfem/particles/particle_set.h>

namespace sphfem
{
template <int dim>
class Domain;

/// The lattice of the domain's nominal spacing at resolution n (Domain::spacing: 2a / n on an
/// L-shape, 2R / (3 2^n) on a ball) over its bounding cube, clipped to the L-shape or the ball
/// (formulas section 9), boundary particles on boundary part 0 with their outward normals.
///
/// L-shape (n even, so that the re-entrant faces are lattice planes): the lattice points of
/// the closed domain; volumes dx^d, or with `half_boundary_volumes` the part of each
/// particle's lattice cell that lies in the domain (1/2 on a face, 3/4 at the re-entrant
/// corner in 2D). Ball: the lattice points at least dx/2 inside the sphere, volume dx^d, and
/// particles on the sphere at about dx (equal angles in 2D, a Fibonacci spiral in 3D) sharing
/// equally the measure the inner particles leave.
template <int dim>
ParticleSet<dim>
clipped_lattice(const Domain<dim>& domain, unsigned int n, bool half_boundary_volumes);
} // namespace sphfem

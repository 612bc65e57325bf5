#pragma once

#include <sphfem/particles/particle_set.h>

namespace sphfem
{
template <int dim>
class Domain;

/// The support points of FE_Q(`degree`) on the domain's mesh of resolution `n` as particles
/// (formulas section 9), so that particles and elements share every node: volumes from the
/// Gauss-Lobatto lumped mass (the integral of each shape function by the Gauss-Lobatto rule at
/// the nodes), a boundary particle on the parts (boundary ids) of the faces it lies on, its
/// outward normal the normalised mean of theirs at the node (mapped with the elements' mapping,
/// so a curved boundary's own normal), and a spacing the domain's nominal h / degree in every
/// direction.
template <int dim>
ParticleSet<dim>
mesh_node_particles(const Domain<dim>& domain, unsigned int n, unsigned int degree);
} // namespace sphfem

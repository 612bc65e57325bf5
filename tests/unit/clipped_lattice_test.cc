#include <sphfem/core/domain.h>
#include <sphfem/particles/clipped_lattice.h>
#include <sphfem/particles/mesh_node_particles.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

template <int dim>
double total_volume(const ParticleSet<dim>& particles)
{
  return std::accumulate(particles.volume.begin(), particles.volume.end(), 0.0);
}

/// The index of the particle of `set` at x, or set.size().
template <int dim>
unsigned int particle_at(const ParticleSet<dim>& set, const dealii::Point<dim>& x)
{
  for (unsigned int i = 0; i < set.size(); ++i)
    if (set.position[i].distance(x) < 1e-12)
      return i;
  return set.size();
}

// The lattice of n + 1 particles per side clipped to the L-shape is the node set of FE_Q(1)
// on its mesh of n cells per side, and the trapezoidal volumes (the part of each cell inside)
// are that mesh's lumped mass: the same positions, volumes, boundary flags and normals (the
// re-entrant corner's (1, -1) / sqrt 2 included), in 2D and 3D, two independent constructions.
// In 3D the point (0, -1, 0) lies on the outer face y = -1 and on the faces x = 0 and z = 0
// of the removed octant: its normal is (1, -1, 1) / sqrt 3.
template <int dim>
void expect_clipped_l_shape_is_the_mesh_nodes(const unsigned int n)
{
  Domain<dim> l_shape;
  l_shape.shape = Shape::l_shape;
  const ParticleSet<dim> lattice = clipped_lattice(l_shape, n, true);
  const ParticleSet<dim> nodes = mesh_node_particles(l_shape, n, 1);
  ASSERT_EQ(lattice.size(), nodes.size());
  for (unsigned int i = 0; i < lattice.size(); ++i)
  {
    const unsigned int j = particle_at(nodes, lattice.position[i]);
    ASSERT_LT(j, nodes.size()) << lattice.position[i];
    EXPECT_NEAR(lattice.volume[i], nodes.volume[j], 1e-15) << lattice.position[i];
    EXPECT_EQ(lattice.on_boundary(i), nodes.on_boundary(j)) << lattice.position[i];
    // In 3D a mesh node sums the normals of its faces, as many from a plane as the plane has
    // faces at the node; the lattice takes each plane once.
    if (dim == 2)
    {
      EXPECT_LT((lattice.outward_normal(i) - nodes.outward_normal(j)).norm(), 1e-14)
          << lattice.position[i];
    }
    if (lattice.on_boundary(i))
    {
      EXPECT_NEAR(lattice.outward_normal(i).norm(), 1.0, 1e-15);
    }
  }
  EXPECT_NEAR(total_volume(lattice), l_shape.measure(), 1e-13);
  EXPECT_DOUBLE_EQ(lattice.spacing[0], 2.0 / n);
}

TEST(ClippedLattice, OnTheLShapeItIsTheMeshNodesWithTheLumpedMass)
{
  expect_clipped_l_shape_is_the_mesh_nodes<2>(8);
  expect_clipped_l_shape_is_the_mesh_nodes<3>(4);
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  const ParticleSet<2> lattice = clipped_lattice(l_shape, 8, true);
  const unsigned int corner = particle_at(lattice, dealii::Point<2>(0.0, 0.0));
  EXPECT_DOUBLE_EQ(lattice.volume[corner], 0.75 * 0.25 * 0.25);
  EXPECT_LT(
      (lattice.outward_normal(corner) - dealii::Tensor<1, 2>({1.0, -1.0}) / std::sqrt(2.0)).norm(),
      1e-15);
  Domain<3> l_shape_3d;
  l_shape_3d.shape = Shape::l_shape;
  const ParticleSet<3> lattice_3d = clipped_lattice(l_shape_3d, 4, true);
  const unsigned int edge = particle_at(lattice_3d, dealii::Point<3>(0.0, -1.0, 0.0));
  EXPECT_LT(
      (lattice_3d.outward_normal(edge) - dealii::Tensor<1, 3>({1.0, -1.0, 1.0}) / std::sqrt(3.0))
          .norm(),
      1e-15);
  // Without 'Half end volumes' every particle has dx^2, as on the box.
  const ParticleSet<2> plain = clipped_lattice(l_shape, 8, false);
  for (const double volume : plain.volume)
    EXPECT_DOUBLE_EQ(volume, 0.0625);
}

// On the disc and the ball: every inner particle at least dx/2 inside with dx^d, the sphere's
// particles on it with the radial normal, about dx apart, and the volumes adding up to the
// measure pi R^2 or 4/3 pi R^3.
template <int dim>
void expect_clipped_ball(const unsigned int refinements, const double radius)
{
  Domain<dim> ball;
  ball.shape = Shape::ball;
  ball.radius = radius;
  const ParticleSet<dim> particles = clipped_lattice(ball, refinements, false);
  // The spacing of the mesh, 3 2^refinements cells across.
  const double dx = 2.0 * radius / (3 << refinements);
  unsigned int on_sphere = 0;
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const auto& x = particles.position[i];
    if (!particles.on_boundary(i))
    {
      EXPECT_LT(x.norm(), radius - 0.5 * dx);
      EXPECT_DOUBLE_EQ(particles.volume[i], std::pow(dx, dim));
      continue;
    }
    ++on_sphere;
    EXPECT_NEAR(x.norm(), radius, 1e-13 * radius);
    EXPECT_LT((particles.outward_normal(i) - x / radius).norm(), 1e-14);
    // A boundary particle holds about half a cell, as the trapezoidal rule gives it.
    EXPECT_GT(particles.volume[i], 0.3 * std::pow(dx, dim));
    EXPECT_LT(particles.volume[i], 0.8 * std::pow(dx, dim));
  }
  const double area = dim == 2 ? 2 * pi * radius : 4 * pi * radius * radius;
  EXPECT_NEAR(on_sphere, area / std::pow(dx, dim - 1), 1.0);
  EXPECT_NEAR(total_volume(particles), ball.measure(), 1e-12 * ball.measure());
}

TEST(ClippedLattice, OnTheBallTheVolumesAddUpToItsMeasure)
{
  expect_clipped_ball<2>(4, 1.0);
  expect_clipped_ball<2>(3, 2.5);
  expect_clipped_ball<3>(2, 1.0);
}
} // namespace
} // namespace sphfem

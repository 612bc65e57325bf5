#include <sphfem/core/domain.h>
#include <sphfem/particles/mesh_node_particles.h>
#include <sphfem/particles/particle_set.h>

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

/// The indices of `particles` in lexicographic order of their positions (y, then x).
std::vector<unsigned int> by_position(const ParticleSet<2>& particles)
{
  std::vector<unsigned int> order(particles.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
    const auto& x = particles.position[a];
    const auto& y = particles.position[b];
    return std::abs(x[1] - y[1]) > 1e-12 ? x[1] < y[1] : x[0] < y[0];
  });
  return order;
}

double total_volume(const ParticleSet<2>& particles)
{
  return std::accumulate(particles.volume.begin(), particles.volume.end(), 0.0);
}

// On a box the nodes of FE_Q(1) are the lattice, their lumped mass its trapezoidal weights.
TEST(MeshNodeParticles, OnABoxTheyAreTheLatticeWithTrapezoidalVolumes)
{
  Domain<2> box;
  box.edge_lengths = {{1.0, 0.5}};
  const ParticleSet<2> nodes = mesh_node_particles(box, 10, 1);
  const ParticleSet<2> lattice = ParticleSet<2>::lattice(box.edge_lengths, 11, true);
  ASSERT_EQ(nodes.size(), lattice.size());
  const auto node_order = by_position(nodes), lattice_order = by_position(lattice);
  for (unsigned int k = 0; k < nodes.size(); ++k)
  {
    const unsigned int i = node_order[k], j = lattice_order[k];
    EXPECT_LT(nodes.position[i].distance(lattice.position[j]), 1e-14);
    EXPECT_NEAR(nodes.volume[i], lattice.volume[j], 1e-15);
    EXPECT_EQ(nodes.faces[i], lattice.faces[j]) << nodes.position[i];
    EXPECT_LT((nodes.outward_normal(i) - lattice.outward_normal(j)).norm(), 1e-14)
        << nodes.position[i];
  }
  EXPECT_DOUBLE_EQ(nodes.spacing[0], 0.1);
}

// The Gauss-Lobatto rule integrates the constant exactly on straight cells: the volumes add up
// to the area 3 of the L-shape, whose perimeter 8 carries 4 n nodes of FE_Q(1) and 4 n p of
// FE_Q(p); every boundary node's normal is a unit vector.
TEST(MeshNodeParticles, LShapeVolumesAddUpToItsAreaAndItsPerimeterCarriesItsNodes)
{
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  for (const unsigned int degree : {1u, 2u, 3u})
  {
    const ParticleSet<2> nodes = mesh_node_particles(l_shape, 8, degree);
    EXPECT_NEAR(total_volume(nodes), 3.0, 1e-13) << degree;
    unsigned int on_boundary = 0;
    for (unsigned int i = 0; i < nodes.size(); ++i)
    {
      if (!nodes.on_boundary(i))
      {
        EXPECT_EQ(nodes.outward_normal(i).norm(), 0.0);
        continue;
      }
      ++on_boundary;
      EXPECT_NEAR(nodes.outward_normal(i).norm(), 1.0, 1e-14);
    }
    EXPECT_EQ(on_boundary, 4u * 8u * degree) << degree;
  }
}

// On the disc the isoparametric mapping follows the circle: the volumes add up to pi and the
// boundary nodes lie on the circle with the radial normal, to the accuracy of the mapping.
TEST(MeshNodeParticles, DiscNodesLieOnTheCircleWithItsNormal)
{
  Domain<2> disc;
  disc.shape = Shape::ball;
  for (const unsigned int degree : {1u, 2u})
  {
    const ParticleSet<2> nodes = mesh_node_particles(disc, 3, degree);
    // Straight cells: the area of the regular 32-gon inscribed in the circle, 16 sin(pi / 16);
    // the quadratic mapping's is below pi by O(h^4).
    if (degree == 1)
      EXPECT_NEAR(total_volume(nodes), 16 * std::sin(pi / 16), 1e-13);
    else
      EXPECT_NEAR(total_volume(nodes), pi, 1e-4);
    unsigned int on_boundary = 0;
    for (unsigned int i = 0; i < nodes.size(); ++i)
      if (nodes.on_boundary(i))
      {
        ++on_boundary;
        const dealii::Point<2>& x = nodes.position[i];
        EXPECT_NEAR(x.norm(), 1.0, 1e-12);
        EXPECT_LT((nodes.outward_normal(i) - x / x.norm()).norm(), degree == 1 ? 1e-12 : 1e-3) << x;
      }
    // Four boundary faces of the five-cell disc, refined three times.
    EXPECT_EQ(on_boundary, 4u * 8u * degree) << degree;
  }
}
} // namespace
} // namespace sphfem

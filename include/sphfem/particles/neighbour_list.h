#pragma once

#include <vector>

namespace sphfem
{
template <int dim>
struct ParticleSet;

/// The neighbours of every particle within its support: in 1D by binary search in the sorted
/// positions, otherwise with a cell list of cells as wide as the largest support (O(N) for a
/// set of bounded density). Particle i is its own first neighbour, the others follow in
/// increasing index.
template <int dim>
class NeighbourList
{
public:
  /// Neighbours j of i with |x_j - x_i| < support_factor * h_i.
  NeighbourList(const ParticleSet<dim>& particles, double support_factor);

  /// Indices of the neighbours of particle i (itself included).
  const std::vector<unsigned int>& of(unsigned int i) const { return neighbours[i]; }

private:
  std::vector<std::vector<unsigned int>> neighbours;
};
} // namespace sphfem

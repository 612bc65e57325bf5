#pragma once

#include <string>
#include <vector>

namespace sphfem
{
/// Particles on [0, L], sorted, the first and the last on the ends, each with its volume and
/// its smoothing length.
struct ParticleSet
{
  std::vector<double> position;
  std::vector<double> volume;
  std::vector<double> smoothing_length;

  unsigned int size() const { return position.size(); }

  /// How far particle i is from its neighbours: half the distance between its two
  /// neighbours, or the distance to its only one at an end.
  double local_spacing(unsigned int i) const;

  /// N particles x_j = j L / (N - 1), volumes L / (N - 1), or half that at the two ends.
  static ParticleSet uniform(unsigned int n, double length, bool half_end_volumes);

  /// Uniform positions with every interior particle moved by a uniformly random fraction, at
  /// most `fraction`, of the spacing (fixed `seed`); volumes from the midpoints.
  static ParticleSet perturbed(unsigned int n, double length, double fraction, unsigned int seed);

  /// Spacing growing geometrically from left to right, the last spacing `last_over_first`
  /// times the first (the same family at every n); volumes from the midpoints.
  static ParticleSet graded(unsigned int n, double length, double last_over_first);

  /// Sets every smoothing length to `ratio` times the particle's local spacing.
  void set_smoothing_lengths(double ratio);
};

/// The neighbours of every particle within its support, found in O(N log N) by binary
/// search in the sorted positions (a 2D/3D set would use a cell list behind the same
/// interface). Particle i is its own first neighbour.
class NeighbourList
{
public:
  /// Neighbours j of i with |x_j - x_i| < support_factor * h_i.
  NeighbourList(const ParticleSet& particles, double support_factor);

  /// Indices of the neighbours of particle i (itself included).
  const std::vector<unsigned int>& of(unsigned int i) const { return neighbours[i]; }

private:
  std::vector<std::vector<unsigned int>> neighbours;
};
} // namespace sphfem

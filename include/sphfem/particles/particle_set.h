#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <string>
#include <vector>

namespace sphfem
{
/// Particles in a box [0, L_1] x ... x [0, L_d] (the bar [0, L] in 1D), each with its
/// volume, its smoothing length and the faces of the box it lies on. Boundary parts (faces)
/// are numbered as the box's: 2k and 2k + 1 the faces x_k = 0 and x_k = L_k.
template <int dim>
struct ParticleSet
{
  std::vector<dealii::Point<dim>> position;
  std::vector<double> volume;
  std::vector<double> smoothing_length;
  /// Bit f is set when the particle lies on face f (boundary part f); 0 for an interior
  /// particle.
  std::vector<unsigned int> faces;
  /// The outward unit normals of a set not on a box (zero for interior particles); empty for
  /// the box's sets, whose normals follow from their faces.
  std::vector<dealii::Tensor<1, dim>> normals;
  /// The lattice spacing along each edge (the nominal one of a perturbed set).
  std::array<double, dim> spacing;
  /// Ghosts (mirror images, particles of another MPI rank) are neighbours of the others whose
  /// own operator rows are not needed; empty when there are none.
  std::vector<bool> ghost;

  unsigned int size() const { return position.size(); }
  bool on_boundary(unsigned int i) const { return faces[i] != 0; }
  bool is_ghost(unsigned int i) const { return !ghost.empty() && ghost[i]; }

  /// The outward unit normal of a boundary particle: the given one, or on a box that of its
  /// face, or at an edge or a corner the normalised sum of the normals of the faces it lies on.
  dealii::Tensor<1, dim> outward_normal(unsigned int i) const;

  /// How far particle i is from its neighbours. 1D: half the distance between its two
  /// neighbours, or the distance to its only one at an end; otherwise the largest lattice
  /// spacing.
  double local_spacing(unsigned int i) const;

  /// n_k, the particles along each edge of lattice(edge_lengths, n, ...).
  static std::array<unsigned int, dim> lattice_counts(const std::array<double, dim>& edge_lengths,
                                                      unsigned int n);

  /// A lattice of n_k particles along edge k, n_1 = n and n_k = round((n - 1) L_k / L_1) + 1,
  /// x = (i_1 L_1 / (n_1 - 1), ...), the first index running fastest; every volume
  /// dx_1 ... dx_d, or with `half_boundary_volumes` halved once per face the particle lies on
  /// (the trapezoidal weights). In 1D: x_j = j L / (N - 1).
  static ParticleSet
  lattice(const std::array<double, dim>& edge_lengths, unsigned int n, bool half_boundary_volumes);

  /// The lattice with every coordinate of every interior particle moved by a uniformly random
  /// fraction, at most `fraction`, of the spacing (fixed `seed`). Volumes from the midpoints in
  /// 1D, the lattice's otherwise.
  static ParticleSet perturbed(const std::array<double, dim>& edge_lengths,
                               unsigned int n,
                               double fraction,
                               unsigned int seed);

  /// Moves every coordinate of every interior particle by a uniformly random fraction, at
  /// most `fraction`, of the spacing (fixed `seed`), volumes unchanged.
  void perturb_interior(double fraction, unsigned int seed);

  /// Identifies the two faces of each direction k with `periodic[k]` (of a lattice on the box
  /// [0, L_1] x ... x [0, L_d]): the particles on the upper face, images of those on the lower
  /// one, leave, and no particle lies on either face any more (nor has its volume halved
  /// there, as `half_boundary_volumes` did).
  void make_periodic(const std::array<bool, dim>& periodic, bool half_boundary_volumes);

  /// The particles `indices`, in that order, with every attribute (the spacing kept).
  ParticleSet subset(const std::vector<unsigned int>& indices) const;

  /// Sets every smoothing length to `ratio` times the particle's local spacing.
  void set_smoothing_lengths(double ratio);
};

/// The bar's particle sets, ParticleSet<1> on [0, L].
namespace bar_particles
{
/// N particles x_j = j L / (N - 1), volumes L / (N - 1), or half that at the two ends.
ParticleSet<1> uniform(unsigned int n, double length, bool half_end_volumes);

/// Uniform positions with every interior particle moved by a uniformly random fraction, at
/// most `fraction`, of the spacing (fixed `seed`); volumes from the midpoints.
ParticleSet<1> perturbed(unsigned int n, double length, double fraction, unsigned int seed);

/// Spacing growing geometrically from left to right, the last spacing `last_over_first`
/// times the first (the same family at every n); volumes from the midpoints.
ParticleSet<1> graded(unsigned int n, double length, double last_over_first);
} // namespace bar_particles
} // namespace sphfem

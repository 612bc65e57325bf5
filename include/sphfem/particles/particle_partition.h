#pragma once

#include <sphfem/particles/particle_set.h>

#include <deal.II/base/index_set.h>

#include <vector>

namespace sphfem
{
/// Which particles of a set one MPI rank assembles rows for (those it owns) and which others
/// it needs for them (its ghosts): every particle within `reach` of an owned one is owned or a
/// ghost. Indices are those of the whole set, which every rank holds.
template <int dim>
struct ParticlePartition
{
  /// This rank.
  unsigned int rank = 0;
  /// The rank that owns each particle of the set.
  std::vector<unsigned int> owner;
  /// This rank's particles, ascending.
  std::vector<unsigned int> owned;
  /// Particles of other ranks within `reach` of an owned one (and possibly a few more),
  /// ascending.
  std::vector<unsigned int> ghosts;

  /// Every particle owned by rank 0, no ghosts: the serial case.
  static ParticlePartition whole(const ParticleSet<dim>& particles);

  /// Shared among the ranks of an MPI run (by distribute_particles): assembly and solves are
  /// then collective on every rank, also one that owns every particle or none.
  bool spans_ranks = false;

  /// Whether one process holds the whole set: the serial assembly applies.
  bool is_whole() const { return !spans_ranks && ghosts.empty() && owned.size() == owner.size(); }

  bool owns(unsigned int i) const { return owner[i] == rank; }

  /// Sorts `indices` by the rank of their owners, keeping the order within a rank: numbered
  /// so, unknowns at those particles have the rows of each rank in one block.
  void sort_by_rank(std::vector<unsigned int>& indices) const;

  /// This rank's block of unknowns at `indices` sorted by rank.
  dealii::IndexSet block_of(const std::vector<unsigned int>& indices) const;

  /// The owned particles and the ghosts, ascending: what this rank assembles on.
  std::vector<unsigned int> local() const;

  /// The particles local() lists, in that order, the ghosts flagged as such
  /// (ParticleSet::ghost), so that an assembly on them computes the rows of the owned ones
  /// only, each as on the whole set (the neighbours in the same order).
  ParticleSet<dim> local_particles(const ParticleSet<dim>& particles) const;
};

/// In 2D and 3D: the set distributed over the ranks of MPI_COMM_WORLD with the cells of a
/// parallel::distributed::Triangulation (p4est) of the box around it, cells at least `reach`
/// wide: deal.II's Particles::ParticleHandler takes the particles to the ranks owning their
/// cells and sends each rank the particles of the cells around its own as ghost particles,
/// which covers every particle within `reach`. A particle the handler places on two ranks (on
/// a face between their cells) belongs to the lower one.
template <int dim>
ParticlePartition<dim> distribute_particles(const ParticleSet<dim>& particles, double reach);
} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parallel.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_partition.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

namespace sphfem
{
namespace
{
/// A kind with its entries, and how many supports its Laplacian rows reach.
struct KindCase
{
  std::string kind;
  std::map<std::string, std::string> entries;
  unsigned int supports;
};

const std::vector<KindCase> every_kind = {{"sph-classical", {}, 2},
                                          {"sph-classical", {{"Second derivative", "direct"}}, 1},
                                          {"sph-brookshaw", {}, 1},
                                          {"cspm", {}, 1},
                                          {"fpm", {{"Smoothing length ratio", "1.5"}}, 1},
                                          {"rkpm", {}, 1},
                                          {"rkpm", {{"Basis", "linear"}}, 2},
                                          {"mfpm", {}, 1},
                                          {"mfpm-corrected", {}, 1},
                                          {"projection", {{"Projection functions", "W', W''"}}, 1}};

std::string name_of(const KindCase& kind, const std::string& treatment)
{
  std::string name = kind.kind;
  for (const auto& [entry, value] : kind.entries)
    name += ", " + entry + " = " + value;
  return name + ", " + treatment;
}

/// The largest difference between row i of `a` and of `b`, relative to the largest entry of
/// b (rows that vanish by symmetry, such as a normal derivative across a mirror face, are
/// zero only to round-off).
double row_difference(const dealii::SparseMatrix<double>& a,
                      const dealii::SparseMatrix<double>& b,
                      const unsigned int i)
{
  std::map<unsigned int, double> difference;
  for (auto entry = b.begin(i); entry != b.end(i); ++entry)
    difference[entry->column()] -= entry->value();
  for (auto entry = a.begin(i); entry != a.end(i); ++entry)
    difference[entry->column()] += entry->value();
  double worst = 0.0;
  for (const auto& [column, value] : difference)
    worst = std::max(worst, std::abs(value));
  return worst / b.linfty_norm();
}

/// The largest difference over the owned rows of the gradient and the Laplacian; the rows
/// of the others must be empty.
template <int dim>
double owned_row_difference(const ParticleOperators<dim>& on_partition,
                            const ParticleOperators<dim>& whole,
                            const ParticlePartition<dim>& partition)
{
  double worst = 0.0;
  for (unsigned int i = 0; i < partition.owner.size(); ++i)
    if (partition.owns(i))
    {
      worst = std::max(worst, row_difference(on_partition.laplacian, whole.laplacian, i));
      for (unsigned int k = 0; k < dim; ++k)
        worst = std::max(worst, row_difference(on_partition.gradient[k], whole.gradient[k], i));
    }
    else
    {
      for (auto entry = on_partition.laplacian.begin(i); entry != on_partition.laplacian.end(i);
           ++entry)
        EXPECT_EQ(entry->value(), 0.0) << "row " << i << " is not owned";
    }
  return worst;
}

/// Rank `rank` of two that split the set at x_1 = `cut`, with every particle of the other
/// within `reach` of one of its own as a ghost.
template <int dim>
ParticlePartition<dim> split(const ParticleSet<dim>& particles,
                             const double cut,
                             const unsigned int rank,
                             const double reach)
{
  ParticlePartition<dim> partition;
  partition.rank = rank;
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    partition.owner.push_back(particles.position[i][0] < cut ? 0 : 1);
    if (partition.owns(i))
      partition.owned.push_back(i);
  }
  for (unsigned int j = 0; j < particles.size(); ++j)
    if (!partition.owns(j))
      for (const unsigned int i : partition.owned)
        if (particles.position[i].distance(particles.position[j]) < reach)
        {
          partition.ghosts.push_back(j);
          break;
        }
  return partition;
}

/// For each of `kinds`, truncated and (on a box) mirror: the rows each of two ranks
/// assembles from its particles and the ghosts within the kind's reach are the rows of the
/// whole set, to the last bit; an iterated Laplacian with ghosts one support deep is not.
template <int dim>
void check_rows_on_two_ranks(const Domain<dim>& domain,
                             const unsigned int resolution,
                             const std::string& distribution,
                             const std::vector<KindCase>& kinds)
{
  const std::vector<std::string> treatments = domain.shape == Shape::box
                                                  ? std::vector<std::string>{"truncated", "mirror"}
                                                  : std::vector<std::string>{"truncated"};
  for (const KindCase& kind : kinds)
    for (const std::string& treatment : treatments)
    {
      auto entries = kind.entries;
      entries["Boundary treatment"] = treatment;
      entries["Particle distribution"] = distribution;
      const auto method = create_method<dim>(kind.kind, entries);
      const auto& particle_method = dynamic_cast<const ParticleMethod<dim>&>(*method);
      const ParticleSet<dim> particles = particle_method.particles(domain, resolution);
      const ParticleOperators<dim> whole = particle_method.operators(particles, domain);
      const double support =
          create_kernel("cubic-spline", dim)->support_factor() *
          *std::max_element(particles.smoothing_length.begin(), particles.smoothing_length.end());
      const double cut = 0.5 * (domain.shape == Shape::box ? domain.edge_lengths[0] : 0.0) + 0.013;
      for (unsigned int rank = 0; rank < 2; ++rank)
      {
        const auto partition = split(particles, cut, rank, kind.supports * support);
        ASSERT_FALSE(partition.owned.empty());
        ASSERT_FALSE(partition.ghosts.empty());
        EXPECT_EQ(owned_row_difference(particle_method.operators(particles, domain, partition),
                                       whole, partition),
                  0.0)
            << name_of(kind, treatment) << ", rank " << rank << " in " << dim << "D";
        if (kind.supports == 2)
        {
          const auto too_few = split(particles, cut, rank, support);
          EXPECT_GT(owned_row_difference(particle_method.operators(particles, domain, too_few),
                                         whole, too_few),
                    1e-6)
              << name_of(kind, treatment) << ": ghosts one support deep should not be enough";
        }
      }
    }
}

Domain<2> square_with_free_faces()
{
  Domain<2> domain;
  domain.edge_lengths = {{1.0, 0.75}};
  domain.conditions = {BoundaryCondition::fixed, BoundaryCondition::free, BoundaryCondition::free,
                       BoundaryCondition::fixed};
  return domain;
}

TEST(ParticlePartition, OwnedRowsFromTheirGhostsAreTheWholeSetsRowsIn2D)
{
  check_rows_on_two_ranks<2>(square_with_free_faces(), 24, "uniform", every_kind);
  check_rows_on_two_ranks<2>(square_with_free_faces(), 24, "perturbed", every_kind);
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  check_rows_on_two_ranks<2>(l_shape, 16, "uniform", every_kind);
}

TEST(ParticlePartition, OwnedRowsFromTheirGhostsAreTheWholeSetsRowsIn3D)
{
  Domain<3> cube;
  cube.edge_lengths = {{1.0, 1.0, 1.0}};
  cube.conditions = {BoundaryCondition::fixed, BoundaryCondition::free, BoundaryCondition::fixed,
                     BoundaryCondition::fixed, BoundaryCondition::free, BoundaryCondition::fixed};
  // The iterated Laplacian and a corrected kind, with small supports (the rows of the others
  // are built by the same code and cost more in 3D).
  const std::map<std::string, std::string> small = {{"Smoothing length ratio", "1.5"}};
  check_rows_on_two_ranks<3>(cube, 8, "uniform", {{"sph-classical", small, 2}, {"cspm", small, 1}});
}

TEST(ParticlePartition, TheWholeSetOnOneRank)
{
  ParticleSet<2> particles = ParticleSet<2>::lattice({{1.0, 1.0}}, 5, false);
  particles.set_smoothing_lengths(2.0);
  const auto partition = ParticlePartition<2>::whole(particles);
  EXPECT_TRUE(partition.is_whole());
  EXPECT_EQ(partition.owned.size(), 25u);
  EXPECT_TRUE(partition.local_particles(particles).ghost == std::vector<bool>(25, false));
}

/// Under mpirun -np 2 (the test `mpi/two-ranks`): deal.II's ParticleHandler gives each rank a
/// share, every particle exactly one owner known to every rank, every particle within the
/// reach of an owned one owned or a ghost, and the rows each rank assembles those of the
/// whole set.
template <int dim>
void check_distribution(const Domain<dim>& domain,
                        const unsigned int resolution,
                        const std::string& kind)
{
  const auto method = create_method<dim>(kind);
  const auto& particle_method = dynamic_cast<const ParticleMethod<dim>&>(*method);
  const ParticleSet<dim> particles = particle_method.particles(domain, resolution);
  const ParticlePartition<dim> partition = particle_method.partition(particles);
  EXPECT_TRUE(partition.spans_ranks);
  const auto owned = dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, partition.owned);
  const auto owners = dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, partition.owner);
  EXPECT_EQ(owners[0], owners[1]);
  std::vector<unsigned int> times_owned(particles.size(), 0);
  for (unsigned int rank = 0; rank < 2; ++rank)
  {
    EXPECT_GT(owned[rank].size(), particles.size() / 4) << "rank " << rank << " of " << kind;
    for (const unsigned int i : owned[rank])
    {
      ++times_owned[i];
      EXPECT_EQ(partition.owner[i], rank);
    }
  }
  for (unsigned int i = 0; i < particles.size(); ++i)
    EXPECT_EQ(times_owned[i], 1u) << "particle " << i;

  const unsigned int supports = kind == "sph-classical" ? 2 : 1;
  const double reach =
      supports * create_kernel("cubic-spline", dim)->support_factor() *
      *std::max_element(particles.smoothing_length.begin(), particles.smoothing_length.end());
  // (No ASSERT before the collective calls below: a rank that returned early would leave the
  // other waiting.)
  unsigned int missed = 0;
  for (unsigned int j = 0; j < particles.size(); ++j)
    if (!partition.owns(j) &&
        !std::binary_search(partition.ghosts.begin(), partition.ghosts.end(), j))
      for (const unsigned int i : partition.owned)
        missed += particles.position[i].distance(particles.position[j]) < reach;
  EXPECT_EQ(missed, 0u) << "particles within reach of an owned one neither owned nor ghosts";

  EXPECT_EQ(owned_row_difference(particle_method.operators(particles, domain, partition),
                                 particle_method.operators(particles, domain), partition),
            0.0)
      << kind << " in " << dim << "D";
}

/// Under mpirun -np 2: a set too small to be split (one background cell) is owned by one rank,
/// and the other, owning nothing, still takes part in every collective step: the eigenproblem
/// completes on both, its rows adding up to every unknown.
void check_one_rank_owning_everything()
{
  const auto method = create_method<2>("sph-classical");
  const auto& particle_method = dynamic_cast<const ParticleMethod<2>&>(*method);
  const Domain<2> domain = square_with_free_faces();
  const ParticleSet<2> particles = particle_method.particles(domain, 8);
  const ParticlePartition<2> partition = particle_method.partition(particles);
  EXPECT_TRUE(partition.spans_ranks);
  const auto n_owned = dealii::Utilities::MPI::all_gather(
      MPI_COMM_WORLD, static_cast<unsigned int>(partition.owned.size()));
  EXPECT_EQ(std::min(n_owned[0], n_owned[1]), 0u);
  EXPECT_EQ(n_owned[0] + n_owned[1], particles.size());
  const DiscreteProblem<2> problem = particle_method.eigenproblem(domain, 8);
  ASSERT_TRUE(problem.distributed);
  const MatrixPair whole = gathered(problem);
  EXPECT_EQ(dealii::Utilities::MPI::sum(problem.distributed->owned.n_elements(), MPI_COMM_WORLD),
            whole.A.m());
}

TEST(TwoRanks, ParticleHandlerSharesTheParticlesAndTheirRows)
{
  if (parallel::n_ranks() != 2)
    GTEST_SKIP() << "runs under mpirun -np 2";
  check_distribution<2>(square_with_free_faces(), 40, "sph-classical");
  check_distribution<2>(square_with_free_faces(), 40, "mfpm-corrected");
  Domain<2> disc;
  disc.shape = Shape::ball;
  check_distribution<2>(disc, 3, "cspm");
  Domain<3> cube;
  cube.edge_lengths = {{1.0, 1.0, 1.0}};
  cube.conditions.assign(6, BoundaryCondition::fixed);
  check_distribution<3>(cube, 12, "mfpm");
  check_one_rank_owning_everything();
}
} // namespace
} // namespace sphfem

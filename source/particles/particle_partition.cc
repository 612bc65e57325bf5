#include <sphfem/particles/particle_partition.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/filtered_iterator.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/particles/particle_handler.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>

namespace sphfem
{
template <int dim>
ParticlePartition<dim> ParticlePartition<dim>::whole(const ParticleSet<dim>& particles)
{
  ParticlePartition partition;
  partition.owner.assign(particles.size(), 0);
  partition.owned.resize(particles.size());
  std::iota(partition.owned.begin(), partition.owned.end(), 0u);
  return partition;
}

template <int dim>
void ParticlePartition<dim>::sort_by_rank(std::vector<unsigned int>& indices) const
{
  std::stable_sort(indices.begin(), indices.end(),
                   [&](const unsigned int i, const unsigned int j) { return owner[i] < owner[j]; });
}

template <int dim>
dealii::IndexSet ParticlePartition<dim>::block_of(const std::vector<unsigned int>& indices) const
{
  const auto counted = [&](const auto& predicate) {
    return std::count_if(indices.begin(), indices.end(), predicate);
  };
  const std::size_t first = counted([&](const unsigned int i) { return owner[i] < rank; });
  dealii::IndexSet block(indices.size());
  block.add_range(first, first + counted([&](const unsigned int i) { return owns(i); }));
  block.compress();
  return block;
}

template <int dim>
std::vector<unsigned int> ParticlePartition<dim>::local() const
{
  std::vector<unsigned int> indices;
  std::merge(owned.begin(), owned.end(), ghosts.begin(), ghosts.end(), std::back_inserter(indices));
  return indices;
}

template <int dim>
ParticleSet<dim> ParticlePartition<dim>::local_particles(const ParticleSet<dim>& particles) const
{
  const std::vector<unsigned int> indices = local();
  ParticleSet<dim> local_set = particles.subset(indices);
  local_set.ghost.clear();
  for (const unsigned int i : indices)
    local_set.ghost.push_back(!owns(i));
  return local_set;
}

template <int dim>
ParticlePartition<dim> distribute_particles(const ParticleSet<dim>& particles, const double reach)
{
  const MPI_Comm world = MPI_COMM_WORLD;
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(world);
  const unsigned int n = particles.size();

  // The box around the particles, a little larger so that none is on its boundary, in cells
  // at least `reach` wide.
  dealii::Point<dim> lower = particles.position[0], upper = particles.position[0];
  for (const auto& p : particles.position)
    for (unsigned int k = 0; k < dim; ++k)
    {
      lower[k] = std::min(lower[k], p[k]);
      upper[k] = std::max(upper[k], p[k]);
    }
  std::vector<unsigned int> cells(dim);
  for (unsigned int k = 0; k < dim; ++k)
  {
    const double margin = 1e-3 * std::max(upper[k] - lower[k], reach);
    lower[k] -= margin;
    upper[k] += margin;
    cells[k] = std::max(1.0, std::floor((upper[k] - lower[k]) / reach));
  }
  dealii::parallel::distributed::Triangulation<dim> background(world);
  dealii::GridGenerator::subdivided_hyper_rectangle(background, cells, lower, upper);

  // Each rank hands a block of the particles to the handler, which sends them to their owners.
  dealii::Particles::ParticleHandler<dim> handler(background,
                                                  dealii::StaticMappingQ1<dim>::mapping);
  const auto boxes = dealii::GridTools::compute_mesh_predicate_bounding_box(
      background, dealii::IteratorFilters::LocallyOwnedCell());
  const auto global_boxes = dealii::Utilities::MPI::all_gather(world, boxes);
  std::vector<dealii::Point<dim>> positions;
  std::vector<dealii::types::particle_index> ids;
  for (std::size_t i = std::size_t(n) * rank / n_ranks; i < std::size_t(n) * (rank + 1) / n_ranks;
       ++i)
  {
    positions.push_back(particles.position[i]);
    ids.push_back(i);
  }
  handler.insert_global_particles(positions, global_boxes, {}, ids);
  handler.exchange_ghost_particles();

  std::vector<unsigned int> claimed, seen;
  for (const auto& particle : handler)
    claimed.push_back(particle.get_id());
  for (auto particle = handler.begin_ghost(); particle != handler.end_ghost(); ++particle)
    seen.push_back(particle->get_id());

  // A particle on a face between the cells of two ranks may reach both: the lower rank owns it,
  // the other keeps it as a ghost.
  ParticlePartition<dim> partition;
  partition.rank = rank;
  partition.spans_ranks = true;
  partition.owner.assign(n, n_ranks);
  const auto all_claimed = dealii::Utilities::MPI::all_gather(world, claimed);
  for (unsigned int r = 0; r < n_ranks; ++r)
    for (const unsigned int i : all_claimed[r])
      partition.owner[i] = std::min(partition.owner[i], r);
  for (unsigned int i = 0; i < n; ++i)
    AssertThrow(partition.owner[i] < n_ranks,
                dealii::ExcMessage("particle " + std::to_string(i) + " was found on no rank"));
  for (const unsigned int i : claimed)
    (partition.owner[i] == rank ? partition.owned : seen).push_back(i);
  std::sort(partition.owned.begin(), partition.owned.end());
  std::sort(seen.begin(), seen.end());
  seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  for (const unsigned int i : seen)
    if (partition.owner[i] != rank)
      partition.ghosts.push_back(i);
  return partition;
}

template struct ParticlePartition<1>;
template struct ParticlePartition<2>;
template struct ParticlePartition<3>;
template ParticlePartition<2> distribute_particles(const ParticleSet<2>&, double);
template ParticlePartition<3> distribute_particles(const ParticleSet<3>&, double);
} // namespace sphfem

#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/clipped_lattice.h>
#include <sphfem/particles/mesh_node_particles.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <optional>
#include <sstream>

#include "mirror_signs.h"

namespace sphfem
{
using mirror::fixed_face_signs;
using mirror::mirror_signs;

namespace
{
/// The rows `owned` of `matrix`, which has no others, as the distributed matrices of a
/// collocation problem (B the identity).
std::shared_ptr<const DistributedMatrixPair>
distributed_rows(const dealii::SparseMatrix<double>& matrix, const dealii::IndexSet& owned)
{
  auto distributed = std::make_shared<DistributedMatrixPair>();
  distributed->owned = owned;
  distribute(matrix, owned, distributed->A);
  distributed->identity_mass = true;
  return distributed;
}
} // namespace

namespace
{
/// The row n . G of boundary particle i as (column, value) pairs: in 1D the gradient row itself
/// (u' = 0 and -u' = 0 are one condition, and the bar's Neumann data are u'), otherwise with
/// the outward normal.
template <int dim>
std::vector<std::pair<unsigned int, double>> normal_derivative_row(
    const ParticleOperators<dim>& ops, const ParticleSet<dim>& particles, const unsigned int i)
{
  dealii::Tensor<1, dim> direction;
  if (dim == 1)
    direction[0] = 1.0;
  else
    direction = particles.outward_normal(i);
  std::vector<std::pair<unsigned int, double>> row;
  for (unsigned int k = 0; k < dim; ++k)
    if (direction[k] != 0.0)
      for (auto entry = ops.gradient[k].begin(i); entry != ops.gradient[k].end(i); ++entry)
        row.emplace_back(entry->column(), direction[k] * entry->value());
  return row;
}

/// The datum of boundary particle i's row (n_i . grad u, in 1D u') when du/dn = 1 on boundary
/// part `part`: n_i . n_part for a box face, 1 on a domain with one part.
template <int dim>
double datum_of_unit_normal_derivative(const Domain<dim>& domain,
                                       const ParticleSet<dim>& particles,
                                       const unsigned int i,
                                       const unsigned int part)
{
  if (domain.shape != Shape::box)
    return 1.0;
  const double sign = part % 2 == 0 ? -1.0 : 1.0;
  return dim == 1 ? sign : sign * particles.outward_normal(i)[part / 2];
}

/// Whether a boundary particle lies on a part of the boundary for which `is_held` holds.
template <int dim, typename Predicate>
bool on_part_where(const ParticleSet<dim>& particles, const unsigned int i, Predicate is_held)
{
  for (unsigned int face = 0; face < 2 * dim; ++face)
    if ((particles.faces[i] & (1u << face)) && is_held(face))
      return true;
  return false;
}
} // namespace

template <int dim>
DiscreteProblem<dim> ParticleMethod<dim>::eigenproblem(const Domain<dim>& domain,
                                                       const unsigned int intervals,
                                                       const bool with_strain) const
{
  if (domain.equation->is_displacement())
    return elastic_eigenproblem(domain, intervals, with_strain);
  const ParticleSet<dim> set = particles(domain, intervals);
  const ParticlePartition<dim> share = partition(set);
  const bool mirror = settings.boundary_treatment == BoundaryTreatment::mirror;

  // With mirror boundaries, du/dn = 1 on a free part p moves the ghosts across it by 2 d (d
  // their distance from it): the offsets whose Laplacian is that part's load.
  std::vector<unsigned int> mirrored_parts;
  std::vector<GhostOffset> unit_normal_derivative;
  if (mirror)
    for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
      if (domain.condition(part) == BoundaryCondition::free)
      {
        mirrored_parts.push_back(part);
        unit_normal_derivative.push_back(
            [part, &domain](const unsigned int face, const dealii::Point<dim>& p) {
              if (face != part)
                return 0.0;
              const double foot = face % 2 == 0 ? 0.0 : domain.edge_lengths[face / 2];
              return 2.0 * std::abs(p[face / 2] - foot);
            });
      }
  const OwnedRows owned =
      owned_rows(set, domain, fixed_face_signs(domain), share, unit_normal_derivative);
  const ParticleOperators<dim>& ops = owned.operators;

  // Interior particles stay; a particle on a fixed face drops out; one on free faces only is
  // eliminated through its row n . G u = 0, or with mirror boundaries stays with its
  // Laplacian row.
  std::vector<unsigned int> kept, eliminated;
  for (unsigned int i = 0; i < set.size(); ++i)
    if (!set.on_boundary(i))
      kept.push_back(i);
    else if (!on_part_where(set, i, [&](const unsigned int face) {
               return domain.condition(face) == BoundaryCondition::fixed;
             }))
      (mirror ? kept : eliminated).push_back(i);
  share.sort_by_rank(kept);
  const unsigned int n_kept = kept.size(), n_eliminated = eliminated.size();

  std::vector<int> kept_index(set.size(), -1), eliminated_index(set.size(), -1);
  for (unsigned int k = 0; k < n_kept; ++k)
    kept_index[kept[k]] = k;
  for (unsigned int b = 0; b < n_eliminated; ++b)
    eliminated_index[eliminated[b]] = b;

  // u_B = -G_BB^{-1} G_BK u_K, on the kept particles the boundary rows reach; every rank
  // eliminates with the rows of all the boundary particles.
  std::vector<std::vector<std::pair<unsigned int, double>>> rows(n_eliminated);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    if (share.owns(eliminated[b]))
      rows[b] = normal_derivative_row(ops, set, eliminated[b]);
  if (share.spans_ranks)
  {
    std::vector<MatrixEntry> owned_entries;
    for (unsigned int b = 0; b < n_eliminated; ++b)
      for (const auto& [column, value] : rows[b])
        owned_entries.push_back({b, column, value});
    rows.assign(n_eliminated, {});
    for (const auto& entry : all_gathered(owned_entries))
      rows[entry.row].emplace_back(entry.column, entry.value);
  }
  std::vector<unsigned int> reached;
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (const auto& [column, value] : rows[b])
      if (kept_index[column] >= 0)
        reached.push_back(kept_index[column]);
  std::sort(reached.begin(), reached.end());
  reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
  std::vector<int> reached_index(n_kept, -1);
  for (unsigned int t = 0; t < reached.size(); ++t)
    reached_index[reached[t]] = t;

  dealii::FullMatrix<double> g_bb(n_eliminated, n_eliminated),
      elimination(n_eliminated, reached.size());
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (const auto& [column, value] : rows[b])
    {
      if (eliminated_index[column] >= 0)
        g_bb(b, eliminated_index[column]) += value;
      else if (kept_index[column] >= 0)
        elimination(b, reached_index[kept_index[column]]) -= value;
    }
  if (n_eliminated > 0)
  {
    g_bb.gauss_jordan();
    dealii::FullMatrix<double> product(n_eliminated, reached.size());
    g_bb.mmult(product, elimination);
    elimination = product;
  }

  std::vector<std::vector<std::pair<unsigned int, double>>> elimination_rows(n_eliminated);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (unsigned int t = 0; t < reached.size(); ++t)
      if (elimination(b, t) != 0.0)
        elimination_rows[b].emplace_back(reached[t], elimination(b, t));

  // Row i of `op` times `scale` on the kept particles, into row `row` of `builder`: the
  // eliminated values through elimination_rows, the fixed ones zero.
  const auto add_on_kept = [&](SparseRowBuilder& builder, const unsigned int row,
                               const dealii::SparseMatrix<double>& op, const unsigned int i,
                               const double scale) {
    for (auto entry = op.begin(i); entry != op.end(i); ++entry)
    {
      const unsigned int column = entry->column();
      const double value = scale * entry->value();
      if (kept_index[column] >= 0)
        builder.add(row, kept_index[column], value);
      else if (eliminated_index[column] >= 0)
        for (const auto& [l, factor] : elimination_rows[eliminated_index[column]])
          builder.add(row, l, value * factor);
    }
  };
  // Row i of `op` applied to `values` given at the eliminated particles only.
  const auto on_eliminated = [&](const dealii::SparseMatrix<double>& op, const unsigned int i,
                                 const dealii::Vector<double>& values) {
    double sum = 0.0;
    for (auto entry = op.begin(i); entry != op.end(i); ++entry)
      if (eliminated_index[entry->column()] >= 0)
        sum += entry->value() * values[eliminated_index[entry->column()]];
    return sum;
  };

  // A = -(L_KK + L_KB elimination), this rank's rows.
  SparseRowBuilder a(n_kept, n_kept);
  for (unsigned int k = 0; k < n_kept; ++k)
    if (share.owns(kept[k]))
      add_on_kept(a, k, ops.laplacian, kept[k], -1.0);

  DiscreteProblem<dim> problem;
  problem.patterns = {std::make_shared<dealii::SparsityPattern>()};
  a.build(*problem.patterns[0], problem.A);
  if (share.spans_ranks)
  {
    problem.distributed = distributed_rows(problem.A, share.block_of(kept));
    problem.A.clear();
  }
  for (const unsigned int i : kept)
    problem.coordinates.push_back(set.position[i]);
  problem.symmetric = false;
  problem.field_output = make_point_cloud_output<dim>(problem.coordinates);

  // The load of du/dn = 1 on each free part: the eliminated values gain G_BB^-1 d, d the data
  // of their rows n . G u = d, and L_KB carries them to the kept rows (formulas section 10);
  // with mirror boundaries the Laplacian of the ghosts' offsets.
  problem.boundary_load.resize(domain.n_boundary_parts());
  problem.strain_of_boundary_load.resize(domain.n_boundary_parts());
  for (std::size_t m = 0; m < mirrored_parts.size(); ++m)
  {
    dealii::Vector<double>& load = problem.boundary_load[mirrored_parts[m]];
    load.reinit(n_kept);
    for (unsigned int k = 0; k < n_kept; ++k)
      if (share.owns(kept[k]))
        load[k] = owned.laplacian_of_offsets[m][kept[k]];
    if (share.spans_ranks)
      dealii::Utilities::MPI::sum(load, MPI_COMM_WORLD, load);
    else if (with_strain)
      problem.strain_of_boundary_load[mirrored_parts[m]] = owned.x_derivative_of_offsets[m];
  }
  for (unsigned int part = 0; part < problem.boundary_load.size() && !mirror; ++part)
  {
    if (domain.condition(part) != BoundaryCondition::free)
      continue;
    dealii::Vector<double> data(n_eliminated), values(n_eliminated);
    for (unsigned int b = 0; b < n_eliminated; ++b)
      if (set.faces[eliminated[b]] & (1u << part))
        data[b] = datum_of_unit_normal_derivative(domain, set, eliminated[b], part);
    if (n_eliminated > 0)
      g_bb.vmult(values, data);
    dealii::Vector<double>& load = problem.boundary_load[part];
    load.reinit(n_kept);
    for (unsigned int k = 0; k < n_kept; ++k)
      if (share.owns(kept[k]))
        load[k] = on_eliminated(ops.laplacian, kept[k], values);
    if (share.spans_ranks)
      dealii::Utilities::MPI::sum(load, MPI_COMM_WORLD, load);
    else if (with_strain)
    {
      dealii::Vector<double>& strain = problem.strain_of_boundary_load[part];
      strain.reinit(set.size());
      for (unsigned int i = 0; i < set.size(); ++i)
        strain[i] = on_eliminated(ops.gradient[0], i, values);
    }
  }

  // The strain at every particle from its gradient row, the eliminated values through
  // elimination_rows and the fixed ones zero.
  if (with_strain && !share.spans_ranks)
  {
    SparseRowBuilder strain(set.size(), n_kept);
    for (unsigned int i = 0; i < set.size(); ++i)
      add_on_kept(strain, i, ops.gradient[0], i, 1.0);
    problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    strain.build(*problem.patterns.back(), problem.strain);
    problem.strain_points = set.position;
  }
  return problem;
}

template <int dim>
StaticSystem<dim> ParticleMethod<dim>::static_system(const Domain<dim>& domain,
                                                     const StaticProblem<dim>& problem,
                                                     const unsigned int intervals) const
{
  if (domain.n_components() > 1)
    throw InputError("with 'Equation = " + domain.equation->name() +
                     "' the particle kinds give spectra only; their static problems are those of "
                     "the scalar wave equation");
  const ParticleSet<dim> set = particles(domain, intervals);
  const auto load = problem.make_load(domain);
  const auto exact = problem.make_exact_solution(domain);
  const auto exact_gradient = problem.make_exact_gradient(domain);
  const unsigned int n = set.size();
  const auto is_dirichlet = [&](const unsigned int face) {
    return problem.boundary[face].kind == BoundaryKind::dirichlet;
  };
  const ParticlePartition<dim> share = partition(set);

  // Mirror boundaries: the ghosts' offsets from the boundary data, 2 g at the foot of a
  // Dirichlet face, 2 d g_n at distance d from a Neumann one (g_n the outward normal
  // derivative; on the bar the data are u'), and what they add to L u at every particle.
  const auto offset = [&](const unsigned int face, const dealii::Point<dim>& p) {
    const unsigned int k = face / 2;
    const double outward = face % 2 == 0 ? -1.0 : 1.0;
    dealii::Point<dim> foot = p;
    foot[k] = face % 2 == 0 ? 0.0 : domain.edge_lengths[k];
    if (is_dirichlet(face))
      return 2.0 * (dim == 1 ? problem.boundary[face].value : exact->value(foot));
    const double normal_derivative =
        outward * (dim == 1 ? problem.boundary[face].value : exact_gradient->value(foot, k));
    return 2.0 * std::abs(p[k] - foot[k]) * normal_derivative;
  };
  const bool mirror = settings.boundary_treatment == BoundaryTreatment::mirror;
  const OwnedRows owned =
      owned_rows(set, domain, mirror_signs<dim>(domain, is_dirichlet), share, {offset});
  const ParticleOperators<dim>& ops = owned.operators;

  // One unknown per particle, numbered rank by rank.
  std::vector<unsigned int> order(n), unknown(n);
  std::iota(order.begin(), order.end(), 0u);
  share.sort_by_rank(order);
  for (unsigned int u = 0; u < n; ++u)
    unknown[order[u]] = u;

  SparseRowBuilder system(n, n);
  StaticSystem<dim> result;
  result.rhs.reinit(n);
  for (const unsigned int i : share.owned)
  {
    const unsigned int row = unknown[i];
    const bool dirichlet = set.on_boundary(i) && on_part_where(set, i, is_dirichlet);
    if (!set.on_boundary(i) || (mirror && !dirichlet))
    {
      for (auto entry = ops.laplacian.begin(i); entry != ops.laplacian.end(i); ++entry)
        system.add(row, unknown[entry->column()], domain.tension * entry->value());
      result.rhs[row] =
          -load->value(set.position[i]) - domain.tension * owned.laplacian_of_offsets[0][i];
      continue;
    }
    if (dirichlet)
      system.add(row, row, 1.0);
    else
      for (const auto& [column, value] : normal_derivative_row(ops, set, i))
        system.add(row, unknown[column], value);
    if constexpr (dim == 1)
      result.rhs[row] = problem.boundary[set.faces[i] & 1u ? 0 : 1].value;
    else if (dirichlet)
      result.rhs[row] = exact->value(set.position[i]);
    else
    {
      const dealii::Tensor<1, dim> normal = set.outward_normal(i);
      for (unsigned int k = 0; k < dim; ++k)
        result.rhs[row] += normal[k] * exact_gradient->value(set.position[i], k);
    }
  }
  result.system.patterns = {std::make_shared<dealii::SparsityPattern>()};
  system.build(*result.system.patterns[0], result.system.A);
  if (share.spans_ranks)
  {
    dealii::Utilities::MPI::sum(result.rhs, MPI_COMM_WORLD, result.rhs);
    result.system.distributed = distributed_rows(result.system.A, share.block_of(order));
    result.system.A.clear();
  }

  // The values at the particles against the exact solution; the L2 norm with the volumes.
  result.evaluate = [set, problem, domain, unknown](const dealii::Vector<double>& solution) {
    const auto exact = problem.make_exact_solution(domain);
    StaticSolution<dim> evaluated;
    evaluated.coordinates = set.position;
    for (const unsigned int u : unknown)
      evaluated.values.push_back(solution[u]);
    evaluated.n_unknowns = set.size();
    evaluated.spacing = set.spacing[0];
    evaluated.field_output = make_point_cloud_output<dim>(set.position);
    evaluated.error_max = error_norms::nodal_max(evaluated.coordinates, evaluated.values, *exact);
    evaluated.error_l2 =
        error_norms::weighted_l2(evaluated.coordinates, evaluated.values, set.volume, *exact);
    return evaluated;
  };
  return result;
}

template <int dim>
DerivativeSample<dim> ParticleMethod<dim>::derivatives(const Domain<dim>& domain,
                                                       const dealii::Function<dim, double>& f,
                                                       const unsigned int intervals) const
{
  const ParticleSet<dim> set = particles(domain, intervals);
  const ParticleOperators<dim> ops = operators(set, domain);
  const unsigned int n = set.size();
  dealii::Vector<double> values(n), laplacian(n);
  std::array<dealii::Vector<double>, dim> gradient;
  for (unsigned int j = 0; j < n; ++j)
    values[j] = f.value(set.position[j]);
  for (unsigned int k = 0; k < dim; ++k)
  {
    gradient[k].reinit(n);
    ops.gradient[k].vmult(gradient[k], values);
  }
  ops.laplacian.vmult(laplacian, values);

  // Interior: two supports from every face, clear of every stencil a boundary particle is
  // in, also for an iterated Laplacian.
  const double support = create_kernel(settings.kernel, dim)->support_factor();
  std::vector<unsigned int> boundary;
  for (unsigned int b = 0; b < n; ++b)
    if (set.on_boundary(b))
      boundary.push_back(b);
  DerivativeSample<dim> sample;
  for (unsigned int j = 0; j < n; ++j)
  {
    sample.coordinates.push_back(set.position[j]);
    std::array<double, dim> g;
    for (unsigned int k = 0; k < dim; ++k)
      g[k] = gradient[k][j];
    sample.gradient.push_back(g);
    sample.laplacian.push_back(laplacian[j]);
    const double layer = 2 * support * set.smoothing_length[j];
    bool interior = true;
    if (domain.shape == Shape::box)
      for (unsigned int k = 0; k < dim; ++k)
        interior = interior && set.position[j][k] >= layer &&
                   set.position[j][k] <= domain.edge_lengths[k] - layer;
    else
      for (auto b = boundary.begin(); b != boundary.end() && interior; ++b)
        interior = set.position[j].distance(set.position[*b]) >= layer;
    sample.interior.push_back(interior);
  }
  return sample;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template DiscreteProblem<dim> ParticleMethod<dim>::eigenproblem(const Domain<dim>&,              \
                                                                  unsigned int, bool) const;       \
  template StaticSystem<dim> ParticleMethod<dim>::static_system(                                   \
      const Domain<dim>&, const StaticProblem<dim>&, unsigned int) const;                          \
  template DerivativeSample<dim> ParticleMethod<dim>::derivatives(                                 \
      const Domain<dim>&, const dealii::Function<dim, double>&, unsigned int) const;
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

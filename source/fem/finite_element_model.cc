#include <sphfem/core/domain.h>
#include <sphfem/core/parallel.h>

#include "finite_element_assembly.h"
#include "finite_element_model_implementation.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <map>

namespace sphfem
{
const SelectionTable<MassMatrix>& mass_matrix_names()
{
  static const SelectionTable<MassMatrix> names{{"consistent", MassMatrix::consistent},
                                                {"lumped", MassMatrix::lumped},
                                                {"spectral-element", MassMatrix::spectral_element}};
  return names;
}

namespace
{
template <int dim>
std::unique_ptr<dealii::Triangulation<dim>> make_triangulation(const bool distributed)
{
  if (distributed)
    return std::make_unique<dealii::parallel::distributed::Triangulation<dim>>(MPI_COMM_WORLD);
  return std::make_unique<dealii::Triangulation<dim>>();
}

template <int dim>
std::unique_ptr<const dealii::FiniteElement<dim>> make_element(const unsigned int degree,
                                                               const unsigned int n_components)
{
  if (n_components == 1)
    return std::make_unique<dealii::FE_Q<dim>>(degree);
  return std::make_unique<dealii::FESystem<dim>>(dealii::FE_Q<dim>(degree), n_components);
}

/// The directions whose two faces are periodic.
template <int dim>
std::vector<unsigned int> periodic_directions(const Domain<dim>& domain)
{
  std::vector<unsigned int> directions;
  if (domain.shape == Shape::box)
    for (unsigned int d = 0; d < dim; ++d)
      if (domain.condition(2 * d) == BoundaryCondition::periodic)
        directions.push_back(d);
  return directions;
}
} // namespace

template <int dim>
FiniteElementModel<dim>::Implementation::Implementation(const Domain<dim>& domain,
                                                        const FiniteElementSettings& settings,
                                                        const bool may_distribute)
  : domain(domain)
  , settings(settings)
  , distributed(may_distribute && dim > 1 && parallel::n_ranks() > 1)
  , n_components(domain.n_components())
  , triangulation(make_triangulation<dim>(distributed))
  , fe(make_element<dim>(settings.degree, n_components))
{
  domain.make_mesh(*triangulation, settings.resolution);
  if (settings.node_perturbation > 0.0)
    dealii::GridTools::distort_random(settings.node_perturbation, *triangulation,
                                      /*keep_boundary=*/true, settings.random_seed);
  // p4est must know the periodic neighbours, so that a rank's ghost cells reach across.
  if (distributed)
    for (const unsigned int d : periodic_directions(domain))
    {
      std::vector<
          dealii::GridTools::PeriodicFacePair<typename dealii::Triangulation<dim>::cell_iterator>>
          pairs;
      dealii::GridTools::collect_periodic_faces(*triangulation, 2 * d, 2 * d + 1, d, pairs);
      triangulation->add_periodicity(pairs);
    }
  // A curved boundary is followed by a mapping of the elements' degree (isoparametric);
  // straight cells need only the bilinear one.
  if (domain.shape == Shape::ball)
    mapping = std::make_unique<dealii::MappingQ<dim>>(settings.degree);
  else
    mapping = std::make_unique<dealii::MappingQ1<dim>>();
  dof_handler.reinit(*triangulation);
  dof_handler.distribute_dofs(*fe);
  owned_dofs = dof_handler.locally_owned_dofs();
  if (distributed)
    dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
  else
    relevant_dofs = dealii::complete_index_set(dof_handler.n_dofs());

  stiffness_rule = settings.mass_matrix == MassMatrix::spectral_element ? gauss_lobatto() : gauss();
  mass_rule = settings.mass_matrix == MassMatrix::consistent ? gauss() : gauss_lobatto();
}

template <int dim>
dealii::Quadrature<dim> FiniteElementModel<dim>::Implementation::gauss() const
{
  // p + 1 points per direction integrate K and M exactly on affine cells. The bar keeps the
  // p + 3 it has always had (exact too, and cheap in 1D), so that its numbers do not move: the
  // lowest eigenvalues of a fine mesh feel a change of round-off in the matrix entries.
  return dealii::QGauss<dim>(settings.degree + (dim == 1 ? 3 : 1));
}

template <int dim>
dealii::Quadrature<dim> FiniteElementModel<dim>::Implementation::gauss_lobatto() const
{
  return dealii::QGaussLobatto<dim>(settings.degree + 1);
}

template <int dim>
dealii::ComponentMask
FiniteElementModel<dim>::Implementation::normal_component(const unsigned int part) const
{
  std::vector<bool> mask(n_components, false);
  mask[part / 2] = true;
  return dealii::ComponentMask(mask);
}

template <int dim>
void FiniteElementModel<dim>::Implementation::add_periodic_ties(
    dealii::AffineConstraints<double>& constraints) const
{
  for (const unsigned int d : periodic_directions(domain))
  {
    std::vector<
        dealii::GridTools::PeriodicFacePair<typename dealii::DoFHandler<dim>::cell_iterator>>
        pairs;
    dealii::GridTools::collect_periodic_faces(dof_handler, 2 * d, 2 * d + 1, d, pairs);
    dealii::DoFTools::make_periodicity_constraints<dim, dim>(pairs, constraints);
  }
}

template <int dim>
dealii::AffineConstraints<double>
FiniteElementModel<dim>::Implementation::vibration_constraints() const
{
  dealii::AffineConstraints<double> constraints(relevant_dofs);
  std::set<dealii::types::boundary_id> curved_rollers;
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
    switch (domain.condition(part))
    {
    case BoundaryCondition::fixed:
      dealii::DoFTools::make_zero_boundary_constraints(dof_handler, part, constraints);
      break;
    case BoundaryCondition::roller:
      if (domain.shape == Shape::box)
        dealii::DoFTools::make_zero_boundary_constraints(dof_handler, part, constraints,
                                                         normal_component(part));
      else
        curved_rollers.insert(part);
      break;
    case BoundaryCondition::free:
    case BoundaryCondition::periodic:
      break;
    }
  if constexpr (dim > 1)
    if (!curved_rollers.empty())
      dealii::VectorTools::compute_no_normal_flux_constraints(dof_handler, 0, curved_rollers,
                                                              constraints, *mapping);
  // After the held values, as deal.II's step-45 orders them.
  add_periodic_ties(constraints);
  constraints.close();
  return constraints;
}

template <int dim>
typename FiniteElementModel<dim>::Implementation::Elimination
FiniteElementModel<dim>::Implementation::eliminate(
    const dealii::AffineConstraints<double>& constraints) const
{
  Elimination elimination;
  std::vector<dealii::types::global_dof_index> owned_kept;
  for (const auto dof : owned_dofs)
    if (!constraints.is_constrained(dof))
      owned_kept.push_back(dof);

  // Free numbers in DoF order, a contiguous block per rank.
  if (distributed)
    elimination.owned_free = dealii::Utilities::MPI::create_ascending_partitioning(
        MPI_COMM_WORLD,
        owned_kept.size())[dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)];
  else
    elimination.owned_free = dealii::complete_index_set(owned_kept.size());
  elimination.n_free = elimination.owned_free.size();
  const dealii::types::global_dof_index first =
      owned_kept.empty() ? 0 : elimination.owned_free.nth_index_in_set(0);

  elimination.free_index.assign(relevant_dofs.n_elements(), eliminated_dof);
  if (!distributed)
  {
    for (std::size_t k = 0; k < owned_kept.size(); ++k)
      elimination.free_index[relevant_dofs.index_within_set(owned_kept[k])] = first + k;
    elimination.relevant_free = elimination.owned_free;
    elimination.dof_of_free = owned_kept;
  }
  else
  {
    // The ghost DoFs learn their free numbers from their owners.
    dealii::IndexSet ghosts = relevant_dofs;
    ghosts.subtract_set(owned_dofs);
    dealii::LinearAlgebra::distributed::Vector<double> numbers(owned_dofs, ghosts, MPI_COMM_WORLD);
    for (const auto dof : owned_dofs)
      numbers[dof] = -1.0;
    for (std::size_t k = 0; k < owned_kept.size(); ++k)
      numbers[owned_kept[k]] = first + k;
    numbers.update_ghost_values();
    elimination.relevant_free.set_size(elimination.n_free);
    for (const auto dof : relevant_dofs)
      if (numbers[dof] >= 0.0)
      {
        const auto free = static_cast<dealii::types::global_dof_index>(numbers[dof]);
        elimination.free_index[relevant_dofs.index_within_set(dof)] = free;
        elimination.relevant_free.add_index(free);
      }
    elimination.relevant_free.compress();
    for (const auto& block : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, owned_kept))
      elimination.dof_of_free.insert(elimination.dof_of_free.end(), block.begin(), block.end());
  }

  // The held and tied DoFs: their free combinations and prescribed values.
  for (const auto dof : relevant_dofs)
  {
    if (!constraints.is_constrained(dof))
      continue;
    const double value = constraints.get_inhomogeneity(dof);
    if (value != 0.0)
      elimination.prescribed[dof] = value;
    const auto* entries = constraints.get_constraint_entries(dof);
    if (entries == nullptr || entries->empty())
      continue;
    auto& terms = elimination.ties[relevant_dofs.index_within_set(dof)];
    for (const auto& [other, weight] : *entries)
    {
      const auto free = elimination.free(other, relevant_dofs);
      Assert(free != eliminated_dof, dealii::ExcInternalError());
      terms.emplace_back(free, weight);
    }
    elimination.keeps_diagonal =
        elimination.keeps_diagonal && terms.size() == 1 && terms[0].second == 1.0;
  }
  return elimination;
}

template <int dim>
void FiniteElementModel<dim>::Implementation::interpolate_support_points(
    std::vector<dealii::Point<dim>>& points) const
{
  // MappingQ1 maps a unit point to the d-linear interpolation of the cell's vertices; with the
  // weights of the unit support points tabulated once, this is what map_dofs_to_support_points
  // computes through an FEValues object per cell, at a tenth of the cost.
  const std::vector<dealii::Point<dim>>& unit_points = fe->get_unit_support_points();
  const unsigned int n_vertices = dealii::GeometryInfo<dim>::vertices_per_cell;
  std::vector<double> weights(unit_points.size() * n_vertices);
  for (unsigned int j = 0; j < unit_points.size(); ++j)
    for (unsigned int v = 0; v < n_vertices; ++v)
      weights[j * n_vertices + v] =
          dealii::GeometryInfo<dim>::d_linear_shape_function(unit_points[j], v);
  std::vector<dealii::types::global_dof_index> dofs(fe->n_dofs_per_cell());
  for (const auto& cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(dofs);
    for (unsigned int j = 0; j < dofs.size(); ++j)
    {
      dealii::Point<dim> point;
      for (unsigned int v = 0; v < n_vertices; ++v)
        point += weights[j * n_vertices + v] * cell->vertex(v);
      points[dofs[j]] = point;
    }
  }
}

template <int dim>
std::vector<dealii::Point<dim>> FiniteElementModel<dim>::Implementation::support_points(
    const std::vector<dealii::types::global_dof_index>& dofs) const
{
  if (!distributed)
  {
    // Every DoF's point in one vector: a map of a million entries costs more than the
    // assembly of a bilinear mesh.
    std::vector<dealii::Point<dim>> all(dof_handler.n_dofs());
    // The bar keeps deal.II's points, bit for bit those it has always had.
    if (dim > 1 && dynamic_cast<const dealii::MappingQ1<dim>*>(mapping.get()) != nullptr)
      interpolate_support_points(all);
    else
      dealii::DoFTools::map_dofs_to_support_points(*mapping, dof_handler, all);
    std::vector<dealii::Point<dim>> result;
    result.reserve(dofs.size());
    for (const auto dof : dofs)
      result.push_back(all[dof]);
    return result;
  }
  std::map<dealii::types::global_dof_index, dealii::Point<dim>> points;
  dealii::DoFTools::map_dofs_to_support_points(*mapping, dof_handler, points);
  // Every rank knows the points of the DoFs it owns.
  std::vector<AtDof<dealii::Point<dim>>> owned;
  for (const auto& [dof, point] : points)
    if (owned_dofs.is_element(dof))
      owned.push_back({dof, point});
  std::map<dealii::types::global_dof_index, dealii::Point<dim>> all;
  for (const auto& block : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, owned))
    for (const auto& entry : block)
      all[entry.dof] = entry.value;
  std::vector<dealii::Point<dim>> result;
  result.reserve(dofs.size());
  for (const auto dof : dofs)
    result.push_back(all.at(dof));
  return result;
}

template <int dim>
std::vector<unsigned int> FiniteElementModel<dim>::Implementation::components_of(
    const std::vector<dealii::types::global_dof_index>& dofs) const
{
  if (n_components == 1)
    return std::vector<unsigned int>(dofs.size(), 0);
  std::vector<dealii::types::global_dof_index> cell_dofs(fe->n_dofs_per_cell());
  if (!distributed)
  {
    std::vector<unsigned int> component(dof_handler.n_dofs());
    for (const auto& cell : dof_handler.active_cell_iterators())
    {
      cell->get_dof_indices(cell_dofs);
      for (unsigned int i = 0; i < cell_dofs.size(); ++i)
        component[cell_dofs[i]] = fe->system_to_component_index(i).first;
    }
    std::vector<unsigned int> result;
    result.reserve(dofs.size());
    for (const auto dof : dofs)
      result.push_back(component[dof]);
    return result;
  }
  // Every rank knows the components of the DoFs of its cells; the owners tell the others.
  std::vector<AtDof<unsigned int>> owned;
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      cell->get_dof_indices(cell_dofs);
      for (unsigned int i = 0; i < cell_dofs.size(); ++i)
        if (owned_dofs.is_element(cell_dofs[i]))
          owned.push_back({cell_dofs[i], fe->system_to_component_index(i).first});
    }
  std::map<dealii::types::global_dof_index, unsigned int> all;
  for (const auto& block : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, owned))
    for (const auto& entry : block)
      all[entry.dof] = entry.value;
  std::vector<unsigned int> result;
  result.reserve(dofs.size());
  for (const auto dof : dofs)
    result.push_back(all.at(dof));
  return result;
}

template <int dim>
FiniteElementModel<dim>::FiniteElementModel(const Domain<dim>& domain,
                                            const FiniteElementSettings& settings,
                                            const bool distributed)
  : implementation(std::make_shared<const Implementation>(domain, settings, distributed))
{
}

template <int dim>
FiniteElementModel<dim>::~FiniteElementModel() = default;

template <int dim>
dealii::types::global_dof_index FiniteElementModel<dim>::n_dofs() const
{
  return implementation->dof_handler.n_dofs();
}

template class FiniteElementModel<1>;
template class FiniteElementModel<2>;
template class FiniteElementModel<3>;
} // namespace sphfem

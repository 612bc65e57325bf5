#pragma once

// What FiniteElementModel holds, shared by its assembly and its VTU output; not a public
// header.

#include <sphfem/core/domain.h>
#include <sphfem/fem/finite_element_model.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <set>
#include <vector>

namespace sphfem
{
template <int dim>
struct FiniteElementModel<dim>::Implementation
{
  Implementation(const Domain<dim>& domain,
                 const FiniteElementSettings& settings,
                 bool may_distribute);

  /// The DoFs that stay when the DoFs on the boundary parts `eliminated` are removed, numbered
  /// 0, 1, ... in DoF order; under MPI each rank owns a contiguous block of them.
  struct Elimination
  {
    /// Free number of each locally relevant DoF (by its position in relevant_dofs), or
    /// numbers::invalid_dof_index for an eliminated one.
    std::vector<dealii::types::global_dof_index> free_index;
    dealii::IndexSet owned_free;
    dealii::IndexSet relevant_free;
    dealii::types::global_dof_index n_free = 0;
    /// The DoF of every free number, on every rank.
    std::vector<dealii::types::global_dof_index> dof_of_free;

    dealii::types::global_dof_index free(dealii::types::global_dof_index dof,
                                         const dealii::IndexSet& relevant_dofs) const
    {
      return free_index[relevant_dofs.index_within_set(dof)];
    }
  };

  Elimination eliminate(const std::set<dealii::types::boundary_id>& eliminated) const;

  /// The support point of every DoF in `dofs`, in their order, on every rank.
  std::vector<dealii::Point<dim>>
  support_points(const std::vector<dealii::types::global_dof_index>& dofs) const;

  /// Gauss quadrature exact for K and M on affine cells.
  dealii::Quadrature<dim> gauss() const;
  dealii::Quadrature<dim> gauss_lobatto() const;
  const dealii::Quadrature<dim>& stiffness_quadrature() const { return stiffness_rule; }
  const dealii::Quadrature<dim>& mass_quadrature() const { return mass_rule; }
  bool diagonal_mass() const { return settings.mass_matrix != MassMatrix::consistent; }

  const Domain<dim> domain;
  const FiniteElementSettings settings;
  /// A parallel::distributed::Triangulation, the DoFs owned by the ranks.
  const bool distributed;
  std::unique_ptr<dealii::Triangulation<dim>> triangulation;
  const dealii::FE_Q<dim> fe;
  std::unique_ptr<const dealii::Mapping<dim>> mapping;
  dealii::DoFHandler<dim> dof_handler;
  dealii::IndexSet owned_dofs;
  dealii::IndexSet relevant_dofs;
  dealii::Quadrature<dim> stiffness_rule;
  dealii::Quadrature<dim> mass_rule;
};

/// The VTU output of fields given at some DoFs of a model (its free DoFs, or all of them).
template <int dim>
std::shared_ptr<const FieldOutput<dim>> make_finite_element_field_output(
    std::shared_ptr<const typename FiniteElementModel<dim>::Implementation> model,
    std::vector<dealii::types::global_dof_index> dof_of_unknown);
} // namespace sphfem

#pragma once

// What FiniteElementModel holds, shared by its assembly and its VTU output; not a public
// header.

#include <sphfem/core/domain.h>
#include <sphfem/fem/finite_element_model.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>

#include <map>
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

  /// How the unknowns of a problem come from the DoFs: a DoF that no constraint holds is a free
  /// unknown, numbered 0, 1, ... in DoF order (under MPI each rank owns a contiguous block of
  /// them); a DoF held to a value (on a fixed part, the normal component on a roller face) is
  /// eliminated, its value prescribed; a DoF tied to others (its periodic image, the normal
  /// component on a curved roller) is a combination of free unknowns plus a value. The
  /// matrices on the free unknowns are then C^T K C, never a penalty (formulas section 13).
  struct Elimination
  {
    /// Free number of each locally relevant DoF (by its position in relevant_dofs), or
    /// numbers::invalid_dof_index for one that is held or tied.
    std::vector<dealii::types::global_dof_index> free_index;
    /// The tied DoFs among the locally relevant ones (by position), each a list of
    /// (free number, weight).
    std::map<unsigned int, std::vector<std::pair<dealii::types::global_dof_index, double>>> ties;
    /// The prescribed value of every held or tied locally relevant DoF with a nonzero one.
    std::map<dealii::types::global_dof_index, double> prescribed;
    /// Whether every tie is one free unknown with weight 1 (periodic images), so that a
    /// diagonal mass matrix stays diagonal.
    bool keeps_diagonal = true;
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

  /// The unknowns left by `constraints` (closed, on the locally relevant DoFs).
  Elimination eliminate(const dealii::AffineConstraints<double>& constraints) const;

  /// The constraints of free vibration: every component zero on a fixed part, the normal
  /// component on a roller (a box face by its component, a curved part by deal.II's
  /// no-normal-flux constraints), each periodic face tied to its opposite one.
  dealii::AffineConstraints<double> vibration_constraints() const;

  /// Ties each DoF of a periodic face to its image on the opposite face (after the held
  /// values, as deal.II's step-45 orders them; `constraints` is then closed by the caller).
  void add_periodic_ties(dealii::AffineConstraints<double>& constraints) const;

  /// The support point of every DoF in `dofs`, in their order, on every rank.
  std::vector<dealii::Point<dim>>
  support_points(const std::vector<dealii::types::global_dof_index>& dofs) const;

  /// The support point of every DoF of a serial mesh under MappingQ1, by DoF.
  void interpolate_support_points(std::vector<dealii::Point<dim>>& points) const;

  /// The component of every DoF in `dofs`, in their order.
  std::vector<unsigned int>
  components_of(const std::vector<dealii::types::global_dof_index>& dofs) const;

  /// The mask of the component normal to face `part` of a box.
  dealii::ComponentMask normal_component(unsigned int part) const;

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
  /// The field's components (1, or dim for elasticity).
  const unsigned int n_components;
  std::unique_ptr<dealii::Triangulation<dim>> triangulation;
  /// FE_Q(p), or FESystem(FE_Q(p), dim) for a displacement.
  std::unique_ptr<const dealii::FiniteElement<dim>> fe;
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

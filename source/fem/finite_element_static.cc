#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/field_output.h>

#include "cell_matrices.h"
#include "finite_element_assembly.h"
#include "finite_element_model_implementation.h"
#include "free_matrix_assembly.h"

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/vector_tools.h>

#include <map>

namespace sphfem
{
namespace
{
/// The exact solution with its gradient from the gradient expressions, for the H1 error:
/// component a's gradient is components a dim .. a dim + dim - 1 of `gradient`.
template <int dim>
class SolutionWithGradient : public dealii::Function<dim>
{
public:
  SolutionWithGradient(const dealii::Function<dim>& value, const dealii::Function<dim>& gradient)
    : dealii::Function<dim>(value.n_components)
    , value_function(value)
    , gradient_function(gradient)
  {
  }
  double value(const dealii::Point<dim>& p, const unsigned int component = 0) const override
  {
    return value_function.value(p, component);
  }
  dealii::Tensor<1, dim> gradient(const dealii::Point<dim>& p,
                                  const unsigned int component = 0) const override
  {
    dealii::Tensor<1, dim> result;
    for (unsigned int d = 0; d < dim; ++d)
      result[d] = gradient_function.value(p, component * dim + d);
    return result;
  }

private:
  const dealii::Function<dim>& value_function;
  const dealii::Function<dim>& gradient_function;
};
} // namespace

template <int dim>
StaticSystem<dim> FiniteElementModel<dim>::static_system(const StaticProblem<dim>& problem) const
{
  const Implementation& fem = *implementation;
  const Equation<dim>& equation = *fem.domain.equation;
  // The wave equation's T, elasticity's mu: the stiffness form is scaled by it.
  const double T = equation.stiffness_scale(fem.domain);
  const unsigned int dofs_per_cell = fem.fe->n_dofs_per_cell();
  const unsigned int n_components = fem.n_components;

  const auto load = problem.make_load(fem.domain);
  const auto exact = problem.make_exact_solution(fem.domain);
  const auto exact_gradient = problem.make_exact_gradient(fem.domain);

  // The prescribed values: on a Dirichlet part the given end values in 1D, the exact solution
  // at the support points otherwise; on a roller part its normal component. Tractions on the
  // Neumann parts and the rollers (whose normal component they do not reach).
  dealii::AffineConstraints<double> constraints(fem.relevant_dofs);
  std::set<dealii::types::boundary_id> loaded;
  for (unsigned int part = 0; part < problem.boundary.size(); ++part)
    if (fem.domain.condition(part) != BoundaryCondition::periodic)
      switch (problem.boundary[part].kind)
      {
      case BoundaryKind::dirichlet:
      {
        const dealii::Functions::ConstantFunction<dim> end_value(problem.boundary[part].value);
        dealii::VectorTools::interpolate_boundary_values(
            *fem.mapping, fem.dof_handler, part,
            dim == 1 ? static_cast<const dealii::Function<dim>&>(end_value) : *exact, constraints);
        break;
      }
      case BoundaryKind::roller:
        dealii::VectorTools::interpolate_boundary_values(
            *fem.mapping, fem.dof_handler, part, *exact, constraints, fem.normal_component(part));
        loaded.insert(part);
        break;
      case BoundaryKind::neumann:
        loaded.insert(part);
        break;
      }
  fem.add_periodic_ties(constraints);
  constraints.close();
  const auto elimination = fem.eliminate(constraints);
  const auto prescribed_value = [&](const dealii::types::global_dof_index dof) {
    const auto found = elimination.prescribed.find(dof);
    return found == elimination.prescribed.end() ? 0.0 : found->second;
  };

  const dealii::QGauss<dim> load_quadrature(fem.settings.degree + 3);
  const dealii::QGauss<dim - 1> face_quadrature(fem.settings.degree + 3);
  dealii::FEValues<dim> stiffness_values(*fem.mapping, *fem.fe, fem.stiffness_quadrature(),
                                         dealii::update_gradients | dealii::update_JxW_values);
  dealii::FEValues<dim> load_values(*fem.mapping, *fem.fe, load_quadrature,
                                    dealii::update_values | dealii::update_quadrature_points |
                                        dealii::update_JxW_values);
  dealii::FEFaceValues<dim> face_values(*fem.mapping, *fem.fe, face_quadrature,
                                        dealii::update_values | dealii::update_quadrature_points |
                                            dealii::update_normal_vectors |
                                            dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell);
  dealii::FullMatrix<double> cell_stiffness(dofs_per_cell);
  dealii::Vector<double> cell_rhs(dofs_per_cell);
  std::vector<double> load_at_points;
  std::vector<dealii::Vector<double>> vector_load_at_points;
  std::unique_ptr<CellMatrices<dim>> vector_matrices;
  if (n_components > 1)
    vector_matrices = std::make_unique<CellMatrices<dim>>(fem);
  // The traction over rho c^2 at a face point: sigma . n from the exact gradient.
  const auto traction = [&](const dealii::Point<dim>& x, const dealii::Tensor<1, dim>& n,
                            const unsigned int a) {
    double t = 0.0;
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int b = 0; b < n_components; ++b)
        for (unsigned int l = 0; l < dim; ++l)
        {
          const double c = equation.stiffness_coefficient(a, j, b, l);
          if (c != 0.0)
            t += c * exact_gradient->value(x, b * dim + l) * n[j];
        }
    return t;
  };

  // The cell's stiffness (for T = 1) and its load vector with the tractions.
  const auto cell_system = [&](const auto& cell) {
    load_values.reinit(cell);
    cell_rhs = 0;
    if (n_components == 1)
    {
      stiffness_values.reinit(cell);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        for (unsigned int j = i; j < dofs_per_cell; ++j)
        {
          double k = 0;
          for (unsigned int q = 0; q < stiffness_values.n_quadrature_points; ++q)
            k += (stiffness_values.shape_grad(i, q) * stiffness_values.shape_grad(j, q)) *
                 stiffness_values.JxW(q);
          cell_stiffness(i, j) = cell_stiffness(j, i) = k;
        }
      load_at_points.resize(load_quadrature.size());
      load->value_list(load_values.get_quadrature_points(), load_at_points);
      for (unsigned int q = 0; q < load_quadrature.size(); ++q)
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          cell_rhs(i) += load_at_points[q] * load_values.shape_value(i, q) * load_values.JxW(q);
    }
    else
    {
      vector_matrices->compute(cell);
      cell_stiffness = vector_matrices->stiffness;
      vector_load_at_points.resize(load_quadrature.size(), dealii::Vector<double>(n_components));
      load->vector_value_list(load_values.get_quadrature_points(), vector_load_at_points);
      for (unsigned int q = 0; q < load_quadrature.size(); ++q)
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          cell_rhs(i) += vector_load_at_points[q][fem.fe->system_to_component_index(i).first] *
                         load_values.shape_value(i, q) * load_values.JxW(q);
    }
    for (const unsigned int face : cell->face_indices())
      if (cell->at_boundary(face) && loaded.count(cell->face(face)->boundary_id()) > 0)
      {
        face_values.reinit(cell, face);
        const BoundaryDatum& datum = problem.boundary[cell->face(face)->boundary_id()];
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
        {
          const dealii::Tensor<1, dim> n = face_values.normal_vector(q);
          if (n_components > 1)
          {
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              cell_rhs(i) += T *
                             traction(face_values.quadrature_point(q), n,
                                      fem.fe->system_to_component_index(i).first) *
                             face_values.shape_value(i, q) * face_values.JxW(q);
            continue;
          }
          // du/dn: in 1D the given strain u' times the outward normal, otherwise the exact
          // gradient along the normal.
          double du_dn = 0.0;
          if (dim == 1)
            du_dn = datum.value * n[0];
          else
            for (unsigned int d = 0; d < dim; ++d)
              du_dn += exact_gradient->value(face_values.quadrature_point(q), d) * n[d];
          for (unsigned int i = 0; i < dofs_per_cell; ++i)
            cell_rhs(i) += T * du_dn * face_values.shape_value(i, q) * face_values.JxW(q);
        }
      }
  };

  // K (for T = 1) on the free DoFs, the loads, and K_fd g_d of the prescribed values.
  StaticSystem<dim> system;
  system.system.symmetric = true;
  dealii::Vector<double> rhs(elimination.n_free), lifted(elimination.n_free);
  CellUnknowns unknowns;
  std::vector<double> row_values;
  dealii::Vector<double> cell_prescribed(dofs_per_cell), cell_lift(dofs_per_cell);
  const auto cell_unknowns = [&](const auto& cell) -> const CellUnknowns& {
    cell->get_dof_indices(dofs);
    unknowns.reinit(dofs, elimination, fem.relevant_dofs);
    return unknowns;
  };
  const auto add_cell = [&](const auto& cell, auto& matrix) {
    cell_unknowns(cell);
    cell_system(cell);
    if (unknowns.tied)
    {
      add_cell_matrix(matrix, unknowns, cell_stiffness, false, row_values);
      add_cell_vector(rhs, unknowns, cell_rhs);
      for (unsigned int j = 0; j < dofs_per_cell; ++j)
        cell_prescribed[j] = unknowns.free[j] == eliminated_dof ? prescribed_value(dofs[j]) : 0.0;
      cell_stiffness.vmult(cell_lift, cell_prescribed);
      add_cell_vector(lifted, unknowns, cell_lift);
      return;
    }
    const auto& free = unknowns.free;
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
    {
      if (free[i] == eliminated_dof)
        continue;
      rhs[free[i]] += cell_rhs(i);
      for (unsigned int j = 0; j < dofs_per_cell; ++j)
        if (free[j] != eliminated_dof)
          matrix.add(free[i], free[j], cell_stiffness(i, j));
        else
          lifted[free[i]] += cell_stiffness(i, j) * prescribed_value(dofs[j]);
    }
  };

  assemble_on_free_unknowns<dim>(
      fem, elimination, MassPattern::none, T, cell_unknowns,
      [&](const auto& cell, auto& A, auto&) { add_cell(cell, A); }, system.system);
  if (fem.distributed)
  {
    // Every rank added its cells' loads; the right-hand side is whole on every rank.
    dealii::Utilities::MPI::sum(rhs, MPI_COMM_WORLD, rhs);
    dealii::Utilities::MPI::sum(lifted, MPI_COMM_WORLD, lifted);
  }
  rhs.add(-T, lifted);
  system.rhs = std::move(rhs);

  // The solution, with the prescribed values, against the exact solution.
  const auto model = implementation;
  const StaticProblem<dim> problem_copy = problem;
  system.evaluate = [model, elimination, problem_copy](const dealii::Vector<double>& solution) {
    const Implementation& fem = *model;
    const auto exact = problem_copy.make_exact_solution(fem.domain);
    const auto gradient = problem_copy.make_exact_gradient(fem.domain);

    // Every DoF's value, on every rank: the free ones, the prescribed ones, the ties.
    dealii::Vector<double> u(fem.dof_handler.n_dofs());
    for (dealii::types::global_dof_index k = 0; k < elimination.n_free; ++k)
      u[elimination.dof_of_free[k]] = solution[k];
    std::vector<AtDof<double>> known;
    for (const auto& [dof, value] : elimination.prescribed)
      if (!fem.distributed || fem.owned_dofs.is_element(dof))
        known.push_back({dof, value});
    for (const auto& [position, terms] : elimination.ties)
    {
      const auto dof = fem.relevant_dofs.nth_index_in_set(position);
      if (fem.distributed && !fem.owned_dofs.is_element(dof))
        continue;
      double value = 0.0;
      for (const auto& [free, weight] : terms)
        value += weight * solution[free];
      const auto prescribed = elimination.prescribed.find(dof);
      known.push_back(
          {dof, value + (prescribed == elimination.prescribed.end() ? 0.0 : prescribed->second)});
    }
    if (fem.distributed)
    {
      std::vector<AtDof<double>> all;
      for (const auto& block : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, known))
        all.insert(all.end(), block.begin(), block.end());
      known = std::move(all);
    }
    for (const auto& entry : known)
      u[entry.dof] = entry.value;

    StaticSolution<dim> result;
    result.n_unknowns = fem.dof_handler.n_dofs();
    result.spacing = fem.domain.spacing(fem.settings.resolution);
    std::vector<dealii::types::global_dof_index> all_dofs(fem.dof_handler.n_dofs());
    for (dealii::types::global_dof_index i = 0; i < all_dofs.size(); ++i)
      all_dofs[i] = i;
    result.coordinates = fem.support_points(all_dofs);
    if (fem.n_components > 1)
      result.components = fem.components_of(all_dofs);
    result.values.assign(u.begin(), u.end());
    result.error_max =
        error_norms::nodal_max(result.coordinates, result.components, result.values, *exact);

    const SolutionWithGradient<dim> exact_with_gradient(*exact, *gradient);
    dealii::Vector<double> cell_errors(fem.triangulation->n_active_cells());
    const dealii::QGauss<dim> error_quadrature(fem.settings.degree + 4);
    dealii::VectorTools::integrate_difference(*fem.mapping, fem.dof_handler, u, exact_with_gradient,
                                              cell_errors, error_quadrature,
                                              dealii::VectorTools::L2_norm);
    result.error_l2 = dealii::VectorTools::compute_global_error(*fem.triangulation, cell_errors,
                                                                dealii::VectorTools::L2_norm);
    dealii::VectorTools::integrate_difference(*fem.mapping, fem.dof_handler, u, exact_with_gradient,
                                              cell_errors, error_quadrature,
                                              dealii::VectorTools::H1_seminorm);
    result.error_h1 = dealii::VectorTools::compute_global_error(*fem.triangulation, cell_errors,
                                                                dealii::VectorTools::H1_seminorm);
    result.field_output = make_finite_element_field_output<dim>(model, all_dofs);
    return result;
  };
  return system;
}

template StaticSystem<1> FiniteElementModel<1>::static_system(const StaticProblem<1>&) const;
template StaticSystem<2> FiniteElementModel<2>::static_system(const StaticProblem<2>&) const;
template StaticSystem<3> FiniteElementModel<3>::static_system(const StaticProblem<3>&) const;
} // namespace sphfem

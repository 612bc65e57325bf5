#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/field_output.h>
#include <sphfem/core/sparse_row_builder.h>

#include "cell_matrices.h"
#include "finite_element_assembly.h"
#include "finite_element_model_implementation.h"
#include "free_matrix_assembly.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <array>

namespace sphfem
{
template <int dim>
DiscreteProblem<dim> FiniteElementModel<dim>::eigenproblem(const bool with_strain) const
{
  const Implementation& fem = *implementation;
  const auto elimination = fem.eliminate(fem.vibration_constraints());
  const unsigned int dofs_per_cell = fem.fe->n_dofs_per_cell();
  const bool diagonal = fem.diagonal_mass();
  // A lumped mass stays diagonal unless a tie couples components (a curved roller).
  const bool diagonal_pattern = diagonal && elimination.keeps_diagonal;

  std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell);
  CellUnknowns unknowns;
  const auto cell_unknowns = [&](const auto& cell) -> const CellUnknowns& {
    cell->get_dof_indices(dofs);
    unknowns.reinit(dofs, elimination, fem.relevant_dofs);
    return unknowns;
  };

  CellMatrices<dim> cell_matrices(fem);
  std::vector<double> row_values;

  CellCache<dim> cache;
  double element_bound = 0.0;
  const bool curved = fem.domain.shape == Shape::ball;
  // A perturbed mesh has as many shapes as cells: only their bounds are kept.
  const bool reuse_matrices = dim > 1 && !curved && fem.settings.node_perturbation == 0.0;
  // The cell's stiffness and mass matrices and its element bound.
  const auto contribution = [&](const auto& cell) -> const typename CellCache<dim>::Entry* {
    if (curved)
    {
      cell_matrices.compute(cell);
      element_bound =
          std::max(element_bound,
                   element_eigenvalue_bound(cell_matrices.stiffness, cell_matrices.mass, diagonal));
      return nullptr;
    }
    const auto shape = CellCache<dim>::shape_of(cell);
    const typename CellCache<dim>::Entry* known = cache.find(shape);
    if (known == nullptr)
    {
      cell_matrices.compute(cell);
      known = &cache.insert(
          shape, {reuse_matrices ? cell_matrices.stiffness : dealii::FullMatrix<double>(),
                  reuse_matrices ? cell_matrices.mass : dealii::FullMatrix<double>(),
                  element_eigenvalue_bound(cell_matrices.stiffness, cell_matrices.mass, diagonal)});
    }
    else if (!reuse_matrices)
      cell_matrices.compute(cell);
    element_bound = std::max(element_bound, known->bound);
    return reuse_matrices ? known : nullptr;
  };
  const auto add_cell = [&](const auto& cell, auto& A, auto& B) {
    cell_unknowns(cell);
    const typename CellCache<dim>::Entry* const known = contribution(cell);
    add_cell_matrix(A, unknowns, known ? known->stiffness : cell_matrices.stiffness, false,
                    row_values);
    add_cell_matrix(B, unknowns, known ? known->mass : cell_matrices.mass, diagonal_pattern,
                    row_values);
  };
  // K and M for T = rho = 1 have the eigenvalues lambda = (omega / c)^2: the material enters
  // only through c.
  DiscreteProblem<dim> problem;
  problem.symmetric = true;

  assemble_on_free_unknowns<dim>(fem, elimination,
                                 diagonal_pattern ? MassPattern::diagonal : MassPattern::shared,
                                 1.0, cell_unknowns, add_cell, problem);
  if (fem.distributed)
    element_bound = dealii::Utilities::MPI::max(element_bound, MPI_COMM_WORLD);
  problem.eigenvalue_bound = element_bound;

  // The load of a unit datum on each free part: for a scalar field du/dn = 1, r_i = int_part
  // phi_i ds (the traction T du/dn over T, as A = K / T); for a displacement a unit normal
  // stress over mu, r_i = int_part phi_i n_(c_i) ds.
  problem.boundary_load.resize(fem.domain.n_boundary_parts());
  for (unsigned int part = 0; part < problem.boundary_load.size(); ++part)
    if (fem.domain.condition(part) == BoundaryCondition::free)
      problem.boundary_load[part].reinit(elimination.n_free);
  const dealii::QGauss<dim - 1> face_quadrature(fem.settings.degree + 1);
  dealii::FEFaceValues<dim> face_values(*fem.mapping, *fem.fe, face_quadrature,
                                        dealii::update_values | dealii::update_normal_vectors |
                                            dealii::update_JxW_values);
  dealii::Vector<double> cell_load(dofs_per_cell);
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
    if (cell->is_locally_owned() && cell->at_boundary())
      for (const unsigned int face : cell->face_indices())
      {
        if (!cell->at_boundary(face))
          continue;
        dealii::Vector<double>& load = problem.boundary_load[cell->face(face)->boundary_id()];
        if (load.size() == 0)
          continue;
        cell_unknowns(cell);
        face_values.reinit(cell, face);
        const auto weight = [&](const unsigned int i, const unsigned int q) {
          const double value = face_values.shape_value(i, q) * face_values.JxW(q);
          return fem.n_components == 1
                     ? value
                     : value *
                           face_values.normal_vector(q)[fem.fe->system_to_component_index(i).first];
        };
        if (unknowns.tied)
        {
          cell_load = 0;
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              cell_load[i] += weight(i, q);
          add_cell_vector(load, unknowns, cell_load);
          continue;
        }
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          for (unsigned int i = 0; i < dofs_per_cell; ++i)
            if (unknowns.free[i] != eliminated_dof)
              load[unknowns.free[i]] += weight(i, q);
      }
  if (fem.distributed)
    for (auto& load : problem.boundary_load)
      if (load.size() > 0)
        dealii::Utilities::MPI::sum(load, MPI_COMM_WORLD, load);

  problem.coordinates = fem.support_points(elimination.dof_of_free);
  problem.n_components = fem.n_components;
  if (fem.n_components > 1)
    problem.components = fem.components_of(elimination.dof_of_free);
  problem.field_output =
      make_finite_element_field_output<dim>(implementation, elimination.dof_of_free);

  // The strain du_0/dx_0 at each cell's centre, where the derivative of linear elements is
  // exact to second order; a Neumann datum enters the weak form only, so it adds nothing here.
  if (with_strain && !fem.distributed)
  {
    dealii::Point<dim> centre;
    for (unsigned int k = 0; k < dim; ++k)
      centre[k] = 0.5;
    dealii::FEValues<dim> centre_values(*fem.mapping, *fem.fe, dealii::Quadrature<dim>(centre),
                                        dealii::update_gradients |
                                            dealii::update_quadrature_points);
    SparseRowBuilder strain(fem.triangulation->n_active_cells(), elimination.n_free);
    dealii::Vector<double> row_of_cell(dofs_per_cell);
    unsigned int row = 0;
    for (const auto& cell : fem.dof_handler.active_cell_iterators())
    {
      cell_unknowns(cell);
      centre_values.reinit(cell);
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        row_of_cell[i] = fem.fe->system_to_component_index(i).first == 0
                             ? centre_values.shape_grad(i, 0)[0]
                             : 0.0;
      if (unknowns.tied)
      {
        const dealii::Vector<double> condensed = unknowns.condensed(row_of_cell);
        for (std::size_t a = 0; a < unknowns.numbers.size(); ++a)
          strain.add(row, unknowns.numbers[a], condensed[a]);
      }
      else
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          if (unknowns.free[i] != eliminated_dof &&
              (fem.n_components == 1 || fem.fe->system_to_component_index(i).first == 0))
            strain.add(row, unknowns.free[i], row_of_cell[i]);
      problem.strain_points.push_back(centre_values.quadrature_point(0));
      ++row;
    }
    problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    strain.build(*problem.patterns.back(), problem.strain);
  }
  return problem;
}

template DiscreteProblem<1> FiniteElementModel<1>::eigenproblem(bool) const;
template DiscreteProblem<2> FiniteElementModel<2>::eigenproblem(bool) const;
template DiscreteProblem<3> FiniteElementModel<3>::eigenproblem(bool) const;
} // namespace sphfem

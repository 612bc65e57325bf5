#include <sphfem/core/domain.h>

#include "finite_element_model_implementation.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/vector.h>

namespace sphfem
{
template <int dim>
DerivativeSample<dim>
FiniteElementModel<dim>::derivatives(const dealii::Function<dim, double>& f) const
{
  const Implementation& fem = *implementation;
  AssertThrow(!fem.distributed,
              dealii::ExcMessage("the L2 projections of derivatives are computed on a serial "
                                 "mesh on every rank"));
  AssertThrow(fem.n_components == 1,
              dealii::ExcMessage("the L2 projections of derivatives are of a scalar field"));
  const unsigned int n = fem.dof_handler.n_dofs();
  const unsigned int dofs_per_cell = fem.fe->n_dofs_per_cell();
  // Exact for the matrices and accurate for the projection of f.
  const dealii::QGauss<dim> quadrature(fem.settings.degree + 3);

  // The consistent mass matrix, whatever the configuration's mass choice: these are L2
  // projections. gradient[d]_ij = int phi_i d_d phi_j.
  dealii::DynamicSparsityPattern dsp(n);
  dealii::DoFTools::make_sparsity_pattern(fem.dof_handler, dsp);
  dealii::SparsityPattern pattern;
  pattern.copy_from(dsp);
  dealii::SparseMatrix<double> mass(pattern), stiffness(pattern);
  std::vector<dealii::SparseMatrix<double>> gradient(dim);
  for (auto& matrix : gradient)
    matrix.reinit(pattern);
  dealii::Vector<double> load(n);

  dealii::FEValues<dim> values(*fem.mapping, *fem.fe, quadrature,
                               dealii::update_values | dealii::update_gradients |
                                   dealii::update_quadrature_points | dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell);
  std::vector<double> f_values(quadrature.size());
  dealii::FullMatrix<double> cell_mass(dofs_per_cell), cell_stiffness(dofs_per_cell);
  dealii::Vector<double> cell_load(dofs_per_cell);
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
  {
    values.reinit(cell);
    cell->get_dof_indices(dofs);
    f.value_list(values.get_quadrature_points(), f_values);
    // The sums in the order deal.II's MatrixCreator and create_right_hand_side form them.
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      for (unsigned int j = i; j < dofs_per_cell; ++j)
      {
        double m = 0, k = 0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
        {
          m += values.shape_value(i, q) * values.shape_value(j, q) * values.JxW(q);
          k += (values.shape_grad(i, q) * values.shape_grad(j, q)) * values.JxW(q);
        }
        cell_mass(i, j) = cell_mass(j, i) = m;
        cell_stiffness(i, j) = cell_stiffness(j, i) = k;
      }
    cell_load = 0;
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        cell_load(i) += f_values[q] * values.shape_value(i, q) * values.JxW(q);
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
    {
      load(dofs[i]) += cell_load(i);
      for (unsigned int j = 0; j < dofs_per_cell; ++j)
      {
        mass.add(dofs[i], dofs[j], cell_mass(i, j));
        stiffness.add(dofs[i], dofs[j], cell_stiffness(i, j));
      }
    }
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        for (unsigned int j = 0; j < dofs_per_cell; ++j)
          for (unsigned int d = 0; d < dim; ++d)
            gradient[d].add(dofs[i], dofs[j],
                            values.shape_value(i, q) * values.shape_grad(j, q)[d] * values.JxW(q));
  }

  dealii::SparseDirectUMFPACK mass_solver;
  mass_solver.initialize(mass);
  dealii::Vector<double> projection(n), rhs(n);
  mass_solver.vmult(projection, load);

  DerivativeSample<dim> sample;
  std::vector<dealii::types::global_dof_index> all_dofs(n);
  for (unsigned int i = 0; i < n; ++i)
    all_dofs[i] = i;
  sample.coordinates = fem.support_points(all_dofs);
  sample.gradient.resize(n);
  for (unsigned int d = 0; d < dim; ++d)
  {
    dealii::Vector<double> component(n);
    gradient[d].vmult(rhs, projection);
    mass_solver.vmult(component, rhs);
    for (unsigned int i = 0; i < n; ++i)
      sample.gradient[i][d] = component[i];
  }

  // int phi_i w = int_boundary phi_i grad(P f) . n - int grad phi_i . grad(P f).
  stiffness.vmult(rhs, projection);
  rhs *= -1.0;
  const dealii::QGauss<dim - 1> face_quadrature(fem.settings.degree + 3);
  dealii::FEFaceValues<dim> face_values(*fem.mapping, *fem.fe, face_quadrature,
                                        dealii::update_values | dealii::update_gradients |
                                            dealii::update_normal_vectors |
                                            dealii::update_JxW_values);
  std::vector<dealii::Tensor<1, dim>> projection_gradients(face_quadrature.size());
  std::vector<bool> interior(n, false);
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(dofs);
    if (!cell->at_boundary())
      for (const auto dof : dofs)
        interior[dof] = true;
    for (const unsigned int face : cell->face_indices())
      if (cell->at_boundary(face))
      {
        face_values.reinit(cell, face);
        face_values.get_function_gradients(projection, projection_gradients);
        for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          for (unsigned int i = 0; i < dofs_per_cell; ++i)
            rhs(dofs[i]) += projection_gradients[q] * face_values.normal_vector(q) *
                            face_values.shape_value(i, q) * face_values.JxW(q);
      }
  }
  dealii::Vector<double> laplacian(n);
  mass_solver.vmult(laplacian, rhs);
  sample.laplacian.assign(laplacian.begin(), laplacian.end());
  // Interior: the DoFs of cells away from the boundary (for the bar, outside the end
  // elements).
  sample.interior = interior;
  return sample;
}

template DerivativeSample<1>
FiniteElementModel<1>::derivatives(const dealii::Function<1, double>&) const;
template DerivativeSample<2>
FiniteElementModel<2>::derivatives(const dealii::Function<2, double>&) const;
template DerivativeSample<3>
FiniteElementModel<3>::derivatives(const dealii::Function<3, double>&) const;
} // namespace sphfem

#pragma once

// The cell matrices of the equation's stiffness form and of the mass; not a public header.

#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>

#include "finite_element_model_implementation.h"

#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>

#include <algorithm>
#include <array>
#include <vector>

namespace sphfem
{
/// The stiffness and mass matrices of one cell for T = rho = 1 (A = K / (rho c^2),
/// B = M / rho), from the equation's stiffness form.
template <int dim>
class CellMatrices
{
public:
  using Model = typename FiniteElementModel<dim>::Implementation;

  explicit CellMatrices(const Model& fem)
    : n_components(fem.n_components)
    , dofs_per_cell(fem.fe->n_dofs_per_cell())
    , stiffness_values(*fem.mapping,
                       *fem.fe,
                       fem.stiffness_quadrature(),
                       dealii::update_gradients | dealii::update_JxW_values)
    , mass_values(*fem.mapping,
                  *fem.fe,
                  fem.mass_quadrature(),
                  dealii::update_values | dealii::update_JxW_values)
    , gradients(stiffness_values.n_quadrature_points * dofs_per_cell * dim)
    , values(mass_values.n_quadrature_points * dofs_per_cell)
    , stiffness_sums(dofs_per_cell * dofs_per_cell)
    , mass_sums(dofs_per_cell * dofs_per_cell)
    , stiffness(dofs_per_cell)
    , mass(dofs_per_cell)
  {
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      component.push_back(fem.fe->system_to_component_index(i).first);
    const Equation<dim>& equation = *fem.domain.equation;
    for (unsigned int a = 0; a < n_components; ++a)
      for (unsigned int j = 0; j < dim; ++j)
        for (unsigned int b = 0; b < n_components; ++b)
          for (unsigned int l = 0; l < dim; ++l)
            coefficient[((a * dim + j) * n_components + b) * dim + l] =
                equation.stiffness_coefficient(a, j, b, l) +
                geometric_stiffness(equation, a, j, b, l);
  }

  /// Forms `stiffness` and `mass` of the cell.
  template <typename Cell>
  void compute(const Cell& cell)
  {
    stiffness_values.reinit(cell);
    mass_values.reinit(cell);
    copy_shape_functions();
    if (n_components == 1)
      scalar_sums();
    else
      vector_sums();
    for (unsigned int i = 0; i < dofs_per_cell; ++i)
      for (unsigned int j = i; j < dofs_per_cell; ++j)
      {
        stiffness(i, j) = stiffness(j, i) = stiffness_sums[i * dofs_per_cell + j];
        mass(i, j) = mass(j, i) = mass_sums[i * dofs_per_cell + j];
      }
  }

private:
  /// delta_ab sigma_0,jl / mu of a pre-stressed solid (formulas section 12): the total
  /// Lagrangian St Venant-Kirchhoff body's stiffness about sigma_0; zero without one.
  static double geometric_stiffness(const Equation<dim>& equation,
                                    const unsigned int a,
                                    const unsigned int j,
                                    const unsigned int b,
                                    const unsigned int l)
  {
    return equation.prestressed() && a == b ? equation.prestress(j, l) : 0.0;
  }

  /// The shape functions' gradients and values in contiguous arrays, the inner loops' data.
  void copy_shape_functions()
  {
    const unsigned int n_stiffness_points = stiffness_values.n_quadrature_points;
    const unsigned int n_mass_points = mass_values.n_quadrature_points;
    for (unsigned int q = 0; q < n_stiffness_points; ++q)
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        for (unsigned int d = 0; d < dim; ++d)
          gradients[(q * dofs_per_cell + i) * dim + d] = stiffness_values.shape_grad(i, q)[d];
    for (unsigned int q = 0; q < n_mass_points; ++q)
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
        values[q * dofs_per_cell + i] = mass_values.shape_value(i, q);
    std::fill(stiffness_sums.begin(), stiffness_sums.end(), 0.0);
    std::fill(mass_sums.begin(), mass_sums.end(), 0.0);
  }

  /// The same sums, in the same order, as deal.II's MatrixCreator forms them: every entry adds
  /// its quadrature points' terms in increasing q, starting from zero.
  void scalar_sums()
  {
    const auto& stiffness_JxW = stiffness_values.get_JxW_values();
    for (unsigned int q = 0; q < stiffness_values.n_quadrature_points; ++q)
    {
      const double* const point_gradients = &gradients[q * dofs_per_cell * dim];
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        const double* const grad_i = point_gradients + i * dim;
        double* const row = &stiffness_sums[i * dofs_per_cell];
        for (unsigned int j = i; j < dofs_per_cell; ++j)
        {
          const double* const grad_j = point_gradients + j * dim;
          double product = grad_i[0] * grad_j[0];
          for (unsigned int d = 1; d < dim; ++d)
            product += grad_i[d] * grad_j[d];
          row[j] += product * stiffness_JxW[q];
        }
      }
    }
    mass_sums_of_components();
  }

  /// K_ij = sum_q JxW sum_kl d_k phi_i C(c_i, k, c_j, l) d_l phi_j, each shape function of
  /// FESystem(FE_Q(p), dim) one component c_i of the displacement; M_ij = delta(c_i, c_j) int
  /// phi_i phi_j.
  void vector_sums()
  {
    const auto& stiffness_JxW = stiffness_values.get_JxW_values();
    std::vector<double> contracted(dofs_per_cell * n_components * dim);
    for (unsigned int q = 0; q < stiffness_values.n_quadrature_points; ++q)
    {
      const double* const point_gradients = &gradients[q * dofs_per_cell * dim];
      // t_i(b, l) = sum_k d_k phi_i C(c_i, k, b, l).
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        const double* const grad_i = point_gradients + i * dim;
        const double* const c = &coefficient[component[i] * dim * n_components * dim];
        double* const t = &contracted[i * n_components * dim];
        for (unsigned int bl = 0; bl < n_components * dim; ++bl)
        {
          double sum = 0.0;
          for (unsigned int k = 0; k < dim; ++k)
            sum += grad_i[k] * c[k * n_components * dim + bl];
          t[bl] = sum;
        }
      }
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        const double* const t = &contracted[i * n_components * dim];
        double* const row = &stiffness_sums[i * dofs_per_cell];
        for (unsigned int j = i; j < dofs_per_cell; ++j)
        {
          const double* const grad_j = point_gradients + j * dim;
          const double* const t_b = t + component[j] * dim;
          double product = t_b[0] * grad_j[0];
          for (unsigned int l = 1; l < dim; ++l)
            product += t_b[l] * grad_j[l];
          row[j] += product * stiffness_JxW[q];
        }
      }
    }
    mass_sums_of_components();
  }

  void mass_sums_of_components()
  {
    const auto& mass_JxW = mass_values.get_JxW_values();
    for (unsigned int q = 0; q < mass_values.n_quadrature_points; ++q)
    {
      const double* const point_values = &values[q * dofs_per_cell];
      for (unsigned int i = 0; i < dofs_per_cell; ++i)
      {
        double* const row = &mass_sums[i * dofs_per_cell];
        for (unsigned int j = i; j < dofs_per_cell; ++j)
          if (component[i] == component[j])
            row[j] += point_values[i] * point_values[j] * mass_JxW[q];
      }
    }
  }

  const unsigned int n_components;
  const unsigned int dofs_per_cell;
  dealii::FEValues<dim> stiffness_values, mass_values;
  std::vector<double> gradients, values, stiffness_sums, mass_sums;
  std::vector<unsigned int> component;
  std::array<double, dim * dim * dim * dim> coefficient{};

public:
  /// The matrices compute() forms.
  dealii::FullMatrix<double> stiffness, mass;
};
} // namespace sphfem

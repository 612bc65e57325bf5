#include <sphfem/core/sparse_submatrix.h>
#include <sphfem/fem/finite_element_bar.h>
#include <sphfem/solvers/sparse_direct_solver.h>

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/matrix_creator.h>
#include <deal.II/numerics/matrix_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
namespace
{
// subdivided_hyper_cube with colorize = true numbers the ends so.
constexpr dealii::types::boundary_id left_end = 0;
constexpr dealii::types::boundary_id right_end = 1;

/// The DoF sitting at the vertex of one end.
dealii::types::global_dof_index end_dof(const dealii::DoFHandler<1>& dof_handler,
                                        const dealii::types::boundary_id end)
{
  const dealii::IndexSet dofs =
      dealii::DoFTools::extract_boundary_dofs(dof_handler, dealii::ComponentMask(), {end});
  Assert(dofs.n_elements() == 1, dealii::ExcInternalError());
  return *dofs.begin();
}
} // namespace

struct FiniteElementBar::Implementation
{
  Implementation(const Bar& bar, const FiniteElementSettings& settings)
    : bar(bar)
    , settings(settings)
    , fe(settings.degree)
  {
    dealii::GridGenerator::subdivided_hyper_cube(triangulation, settings.n_elements, 0.0,
                                                 bar.length, /*colorize=*/true);
    if (settings.node_perturbation > 0.0)
      dealii::GridTools::distort_random(settings.node_perturbation, triangulation,
                                        /*keep_boundary=*/true, settings.random_seed);
    dof_handler.reinit(triangulation);
    dof_handler.distribute_dofs(fe);

    dealii::DynamicSparsityPattern dsp(dof_handler.n_dofs());
    dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp);
    sparsity.copy_from(dsp);
  }

  /// Gauss rule exact for the mass matrix (degree 2p) and, for polynomial loads up to degree
  /// p + 5, for the load vector too.
  dealii::QGauss<1> exact_quadrature() const { return dealii::QGauss<1>(settings.degree + 3); }

  void assemble_stiffness(dealii::SparseMatrix<double>& stiffness) const
  {
    stiffness.reinit(sparsity);
    dealii::MatrixCreator::create_laplace_matrix(dof_handler, exact_quadrature(), stiffness);
  }

  void assemble_mass(dealii::SparseMatrix<double>& mass) const
  {
    mass.reinit(sparsity);
    if (settings.mass_matrix == MassMatrix::lumped)
      dealii::MatrixCreator::create_mass_matrix(
          dof_handler, dealii::QGaussLobatto<1>(settings.degree + 1), mass);
    else
      dealii::MatrixCreator::create_mass_matrix(dof_handler, exact_quadrature(), mass);
  }

  /// The position of every DoF's support point (a node of the mesh or inside an element).
  std::vector<double> support_coordinates() const
  {
    std::vector<dealii::Point<1>> points(dof_handler.n_dofs());
    dealii::DoFTools::map_dofs_to_support_points(dealii::MappingQ1<1>(), dof_handler, points);
    std::vector<double> coordinates;
    for (const auto& point : points)
      coordinates.push_back(point[0]);
    return coordinates;
  }

  const Bar bar;
  const FiniteElementSettings settings;
  dealii::Triangulation<1> triangulation;
  dealii::FE_Q<1> fe;
  dealii::DoFHandler<1> dof_handler;
  dealii::SparsityPattern sparsity;
};

FiniteElementBar::FiniteElementBar(const Bar& bar, const FiniteElementSettings& settings)
  : implementation(std::make_unique<Implementation>(bar, settings))
{
}

FiniteElementBar::~FiniteElementBar() = default;

unsigned int FiniteElementBar::n_dofs() const
{
  return implementation->dof_handler.n_dofs();
}

DiscreteProblem FiniteElementBar::eigenproblem() const
{
  const Implementation& fem = *implementation;
  const unsigned int n_dofs = fem.dof_handler.n_dofs();

  std::vector<bool> held(n_dofs, false);
  if (fem.bar.left == EndCondition::fixed)
    held[end_dof(fem.dof_handler, left_end)] = true;
  if (fem.bar.right == EndCondition::fixed)
    held[end_dof(fem.dof_handler, right_end)] = true;
  std::vector<unsigned int> free_dofs;
  for (unsigned int i = 0; i < n_dofs; ++i)
    if (!held[i])
      free_dofs.push_back(i);

  dealii::SparseMatrix<double> stiffness, mass;
  fem.assemble_stiffness(stiffness);
  fem.assemble_mass(mass);

  DiscreteProblem problem;
  problem.patterns = {std::make_shared<dealii::SparsityPattern>(),
                      std::make_shared<dealii::SparsityPattern>()};
  extract_submatrix(stiffness, free_dofs, *problem.patterns[0], problem.A);
  extract_submatrix(mass, free_dofs, *problem.patterns[1], problem.B);
  problem.symmetric = true;

  const std::vector<double> support_coordinates = fem.support_coordinates();
  for (const unsigned int i : free_dofs)
    problem.coordinates.push_back(support_coordinates[i]);
  return problem;
}

DerivativeSample FiniteElementBar::derivatives(const dealii::Function<1, double>& f) const
{
  const Implementation& fem = *implementation;
  const unsigned int n = fem.dof_handler.n_dofs();
  const dealii::QGauss<1> quadrature = fem.exact_quadrature();

  // The consistent mass matrix, whatever the configuration's mass choice: these are L2
  // projections.
  dealii::SparseMatrix<double> mass(fem.sparsity), stiffness, gradient(fem.sparsity);
  dealii::MatrixCreator::create_mass_matrix(fem.dof_handler, quadrature, mass);
  fem.assemble_stiffness(stiffness);

  // gradient_ij = int phi_i phi_j'.
  dealii::FEValues<1> values(fem.fe, quadrature,
                             dealii::update_values | dealii::update_gradients |
                                 dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> dofs(fem.fe.n_dofs_per_cell());
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
  {
    values.reinit(cell);
    cell->get_dof_indices(dofs);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int i = 0; i < dofs.size(); ++i)
        for (unsigned int j = 0; j < dofs.size(); ++j)
          gradient.add(dofs[i], dofs[j],
                       values.shape_value(i, q) * values.shape_grad(j, q)[0] * values.JxW(q));
  }

  dealii::SparseDirectUMFPACK mass_solver;
  mass_solver.initialize(mass);
  dealii::Vector<double> rhs(n), projection(n), first(n), second(n);
  dealii::VectorTools::create_right_hand_side(fem.dof_handler, quadrature, f, rhs);
  mass_solver.vmult(projection, rhs);

  gradient.vmult(rhs, projection);
  mass_solver.vmult(first, rhs);

  // int phi_i w = [phi_i (P f)']_0^L - int phi_i' (P f)'.
  stiffness.vmult(rhs, projection);
  rhs *= -1.0;
  rhs[end_dof(fem.dof_handler, right_end)] += dealii::VectorTools::point_gradient(
      fem.dof_handler, projection, dealii::Point<1>(fem.bar.length))[0];
  rhs[end_dof(fem.dof_handler, left_end)] -=
      dealii::VectorTools::point_gradient(fem.dof_handler, projection, dealii::Point<1>(0.0))[0];
  mass_solver.vmult(second, rhs);

  // Interior: outside the two end elements.
  const double first_inner_vertex = fem.triangulation.begin_active()->vertex(1)[0];
  const double last_inner_vertex = fem.triangulation.last_active()->vertex(0)[0];
  DerivativeSample sample;
  sample.coordinates = fem.support_coordinates();
  for (unsigned int i = 0; i < n; ++i)
  {
    sample.first.push_back(first[i]);
    sample.second.push_back(second[i]);
    const double x = sample.coordinates[i];
    const double tolerance = 1e-12 * fem.bar.length;
    sample.interior.push_back(x >= first_inner_vertex - tolerance &&
                              x <= last_inner_vertex + tolerance);
  }
  return sample;
}

StaticSolution FiniteElementBar::solve_static(const StaticProblem& problem) const
{
  const Implementation& fem = *implementation;
  const double EA = fem.bar.axial_stiffness;

  dealii::SparseMatrix<double> stiffness;
  fem.assemble_stiffness(stiffness);
  stiffness *= EA;

  const auto load = problem.make_load(fem.bar);
  dealii::Vector<double> rhs(fem.dof_handler.n_dofs()), solution(fem.dof_handler.n_dofs());
  dealii::VectorTools::create_right_hand_side(fem.dof_handler, fem.exact_quadrature(), *load, rhs);

  // Neumann data u' = g enter as the end force EA u' n, with outward normal n = -1 on the left.
  std::map<dealii::types::global_dof_index, double> prescribed;
  const std::pair<dealii::types::boundary_id, BoundaryDatum> ends[] = {{left_end, problem.left},
                                                                       {right_end, problem.right}};
  for (const auto& [end, datum] : ends)
  {
    const double normal = end == left_end ? -1.0 : 1.0;
    if (datum.kind == BoundaryKind::neumann)
      rhs[end_dof(fem.dof_handler, end)] += EA * datum.value * normal;
    else
      prescribed[end_dof(fem.dof_handler, end)] = datum.value;
  }
  dealii::MatrixTools::apply_boundary_values(prescribed, stiffness, solution, rhs);

  solution = solve_sparse_direct(stiffness, rhs);

  const auto exact = problem.make_exact_solution(fem.bar);
  StaticSolution result;
  result.n_unknowns = fem.dof_handler.n_dofs();
  result.spacing = fem.bar.length / fem.settings.n_elements;
  result.coordinates = fem.support_coordinates();
  for (unsigned int i = 0; i < result.coordinates.size(); ++i)
  {
    result.values.push_back(solution[i]);
    const double exact_value = exact->value(dealii::Point<1>(result.coordinates[i]));
    result.error_max = std::max(result.error_max, std::abs(solution[i] - exact_value));
  }

  dealii::Vector<double> cell_errors(fem.triangulation.n_active_cells());
  const dealii::QGauss<1> error_quadrature(fem.settings.degree + 4);
  dealii::VectorTools::integrate_difference(fem.dof_handler, solution, *exact, cell_errors,
                                            error_quadrature, dealii::VectorTools::L2_norm);
  result.error_l2 = dealii::VectorTools::compute_global_error(fem.triangulation, cell_errors,
                                                              dealii::VectorTools::L2_norm);
  return result;
}
} // namespace sphfem

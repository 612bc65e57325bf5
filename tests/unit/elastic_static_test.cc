#include "spectrum_helpers.h"

#include <sphfem/core/domain.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/sparse_direct_solver.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
using BC = BoundaryCondition;
using BK = BoundaryKind;

template <int dim>
Domain<dim> elastic_box(const std::vector<BC>& faces, const double nu = 0.3)
{
  Domain<dim> domain;
  domain.edge_lengths.fill(1.0);
  domain.conditions = faces;
  domain.equation = make_elasticity<dim>(2.5, nu);
  return domain;
}

template <int dim>
StaticSolution<dim> solve(const Domain<dim>& domain,
                          const StaticProblem<dim>& problem,
                          const FiniteElementSettings& settings)
{
  const StaticSystem<dim> system = FiniteElementModel<dim>(domain, settings).static_system(problem);
  return system.evaluate(solve_sparse_direct(system.system, system.rhs));
}

TEST(ElasticStatic, PatchTestReproducesALinearDisplacementToRoundOff)
{
  // A linear field has constant stress and no body force: every conforming element holds it
  // exactly, on a distorted mesh, with displacements, tractions and a roller on its faces.
  const Domain<2> domain = elastic_box<2>(std::vector<BC>(4, BC::free));
  StaticProblem<2> problem(2);
  problem.load = "0; 0";
  problem.exact_solution = "0.1 + 0.3*x - 0.2*y; -0.05 + 0.1*x + 0.4*y";
  problem.exact_gradient = "0.3; -0.2; 0.1; 0.4";
  problem.boundary = {{BK::dirichlet}, {BK::neumann}, {BK::roller}, {BK::neumann}};
  for (unsigned int p = 1; p <= 2; ++p)
  {
    FiniteElementSettings settings = testing::fe_settings(p, MassMatrix::consistent, 5);
    settings.node_perturbation = 0.3;
    const StaticSolution<2> solution = solve(domain, problem, settings);
    EXPECT_LT(solution.error_max, 1e-13) << "p = " << p;
    EXPECT_LT(solution.error_h1, 1e-12) << "p = " << p;
  }
  const Domain<3> cube = elastic_box<3>(std::vector<BC>(6, BC::free));
  StaticProblem<3> problem3(3);
  problem3.load = "0; 0; 0";
  problem3.exact_solution = "0.3*x - 0.2*y + 0.1*z; 0.1*x + 0.4*y; -0.2*x + 0.05*z + 1";
  problem3.exact_gradient = "0.3; -0.2; 0.1; 0.1; 0.4; 0; -0.2; 0; 0.05";
  problem3.boundary = {{BK::dirichlet}, {BK::neumann}, {BK::roller},
                       {BK::neumann},   {BK::roller},  {BK::neumann}};
  FiniteElementSettings settings = testing::fe_settings(1, MassMatrix::consistent, 3);
  settings.node_perturbation = 0.3;
  EXPECT_LT(solve(cube, problem3, settings).error_max, 1e-13);
}

TEST(ElasticStatic, ManufacturedSolutionConvergesAtPPlusOneInL2AndPInH1)
{
  // u = (sin(pi x) cos(pi y / 2), x^2 y + sin(pi y)) with its body force, displacements on the
  // left and bottom, tractions on the right and top (formulas section 12).
  const Domain<2> domain = elastic_box<2>(std::vector<BC>(4, BC::free), 0.25);
  StaticProblem<2> problem(2);
  problem.exact_solution = "sin(pi*x)*cos(pi*y/2); x^2*y + sin(pi*y)";
  problem.exact_gradient =
      "pi*cos(pi*x)*cos(pi*y/2); -pi/2*sin(pi*x)*sin(pi*y/2); 2*x*y; x^2 + pi*cos(pi*y)";
  // -div sigma = -(mu lap u + (lambda + mu) grad div u).
  problem.load = "-(mu*(-pi^2*sin(pi*x)*cos(pi*y/2) - pi^2/4*sin(pi*x)*cos(pi*y/2)) + "
                 "(lambda + mu)*(-pi^2*sin(pi*x)*cos(pi*y/2) + 2*x)); "
                 "-(mu*(2*y - pi^2*sin(pi*y)) + "
                 "(lambda + mu)*(-pi^2/2*cos(pi*x)*sin(pi*y/2) - pi^2*sin(pi*y)))";
  problem.boundary = {{BK::dirichlet}, {BK::neumann}, {BK::dirichlet}, {BK::neumann}};
  for (unsigned int p = 1; p <= 2; ++p)
  {
    const auto coarse = solve(domain, problem, testing::fe_settings(p, MassMatrix::consistent, 8));
    const auto fine = solve(domain, problem, testing::fe_settings(p, MassMatrix::consistent, 16));
    EXPECT_NEAR(testing::observed_rate(coarse.error_l2, fine.error_l2, 1, 2), p + 1.0, 0.1)
        << "p = " << p;
    EXPECT_NEAR(testing::observed_rate(coarse.error_h1, fine.error_h1, 1, 2), double(p), 0.1)
        << "p = " << p;
  }
}

TEST(ElasticStatic, ElasticDefaultsAreAConsistentManufacturedSolution)
{
  // The defaults of an elastic static problem: every component sin(pi x) sin(pi y) with its
  // body force, fixed on every face; they converge like any manufactured solution.
  const Domain<2> domain = elastic_box<2>(std::vector<BC>(4, BC::fixed));
  const StaticProblem<2> problem(2);
  const auto coarse = solve(domain, problem, testing::fe_settings(2, MassMatrix::consistent, 4));
  const auto fine = solve(domain, problem, testing::fe_settings(2, MassMatrix::consistent, 8));
  EXPECT_NEAR(testing::observed_rate(coarse.error_l2, fine.error_l2, 1, 2), 3.0, 0.15);
  EXPECT_LT(fine.error_l2, 1e-3);
}
} // namespace
} // namespace sphfem

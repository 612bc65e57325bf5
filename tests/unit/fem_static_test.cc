#include <sphfem/core/bar.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/fem/finite_element_bar.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
FiniteElementSettings elements(const unsigned int degree, const unsigned int n_elements)
{
  FiniteElementSettings settings;
  settings.degree = degree;
  settings.n_elements = n_elements;
  return settings;
}

// -u'' = 6x + 12x^2 on [0, 1] (EA = 1): u = 2x - x^3 - x^4, u(0) = u(1) = 0, u'(1) = -5.
StaticProblem polynomial_problem(const BoundaryKind right)
{
  StaticProblem problem;
  problem.load = "6*x + 12*x^2";
  problem.exact_solution = "2*x - x^3 - x^4";
  problem.left = {BoundaryKind::dirichlet, 0.0};
  problem.right =
      right == BoundaryKind::dirichlet ? BoundaryDatum{right, 0.0} : BoundaryDatum{right, -5.0};
  return problem;
}

TEST(FemStatic, LinearElementsAreNodallyExactWithExactlyIntegratedLoad)
{
  const Bar bar;
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
    for (const unsigned int n_elements : {5u, 17u, 64u})
    {
      const StaticSolution solution =
          FiniteElementBar(bar, elements(1, n_elements)).solve_static(polynomial_problem(right));
      EXPECT_EQ(solution.n_unknowns, n_elements + 1);
      EXPECT_LT(solution.error_max, 1e-13) << n_elements << " elements";
      // Between the nodes the linear interpolant is not exact.
      EXPECT_GT(solution.error_l2, 1e-6);
    }
}

TEST(FemStatic, AxialStiffnessScalesTheSolution)
{
  Bar bar;
  bar.axial_stiffness = 4.0;
  StaticProblem problem = polynomial_problem(BoundaryKind::neumann);
  problem.load = "4*(6*x + 12*x^2)";
  const StaticSolution solution = FiniteElementBar(bar, elements(1, 9)).solve_static(problem);
  EXPECT_LT(solution.error_max, 1e-13);
}

TEST(FemStatic, L2ErrorConvergesAtRatePPlusOne)
{
  // The seed's problem (eqs. 3.8-3.9): f = sin(pi x), u = sin(pi x) / pi^2.
  const Bar bar;
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
  {
    StaticProblem problem;
    if (right == BoundaryKind::neumann)
      problem.right = {BoundaryKind::neumann, -1.0 / std::acos(-1.0)};
    for (unsigned int p = 1; p <= 3; ++p)
    {
      std::vector<double> errors;
      const std::vector<unsigned int> meshes = {8, 16, 32, 64};
      for (const unsigned int n_elements : meshes)
        errors.push_back(
            FiniteElementBar(bar, elements(p, n_elements)).solve_static(problem).error_l2);
      for (std::size_t i = 1; i < meshes.size(); ++i)
        EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), p + 1.0, 0.1)
            << "p = " << p << ", " << problem.case_name() << ", " << meshes[i - 1] << " -> "
            << meshes[i] << " elements";
    }
  }
}

TEST(FemStatic, ProblemWithoutDirichletEndIsRejected)
{
  dealii::ParameterHandler prm;
  StaticProblem::declare_parameters(prm);
  prm.enter_subsection("Static problem");
  prm.set("Left condition", "neumann");
  prm.set("Right condition", "neumann");
  prm.leave_subsection();
  try
  {
    StaticProblem::from_parameters(prm, Bar());
    FAIL() << "a neumann-neumann problem was accepted";
  }
  catch (const InputError& error)
  {
    EXPECT_NE(std::string(error.what()).find("not unique"), std::string::npos) << error.what();
  }
}
} // namespace
} // namespace sphfem

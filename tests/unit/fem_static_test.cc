#include "spectrum_helpers.h"
#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>

#include <sphfem/core/input_error.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/fem/finite_element_model.h>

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
  settings.resolution = n_elements;
  return settings;
}

// -u'' = 6x + 12x^2 on [0, 1] (EA = 1): u = 2x - x^3 - x^4, u(0) = u(1) = 0, u'(1) = -5.
StaticProblem<1> polynomial_problem(const BoundaryKind right)
{
  StaticProblem<1> problem;
  problem.load = "6*x + 12*x^2";
  problem.exact_solution = "2*x - x^3 - x^4";
  problem.boundary[0] = {BoundaryKind::dirichlet, 0.0};
  problem.boundary[1] =
      right == BoundaryKind::dirichlet ? BoundaryDatum{right, 0.0} : BoundaryDatum{right, -5.0};
  return problem;
}

TEST(FemStatic, LinearElementsAreNodallyExactWithExactlyIntegratedLoad)
{
  const Domain<1> bar;
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
    for (const unsigned int n_elements : {5u, 17u, 64u})
    {
      const StaticSolution<1> solution =
          testing::fem_static(bar, elements(1, n_elements), polynomial_problem(right));
      EXPECT_EQ(solution.n_unknowns, n_elements + 1);
      EXPECT_LT(solution.error_max, 1e-13) << n_elements << " elements";
      // Between the nodes the linear interpolant is not exact.
      EXPECT_GT(solution.error_l2, 1e-6);
    }
}

TEST(FemStatic, AxialStiffnessScalesTheSolution)
{
  Domain<1> bar;
  bar.tension = 4.0;
  StaticProblem<1> problem = polynomial_problem(BoundaryKind::neumann);
  problem.load = "4*(6*x + 12*x^2)";
  const StaticSolution<1> solution = testing::fem_static(bar, elements(1, 9), problem);
  EXPECT_LT(solution.error_max, 1e-13);
}

TEST(FemStatic, L2ErrorConvergesAtRatePPlusOne)
{
  // The seed's problem (eqs. 3.8-3.9): f = sin(pi x), u = sin(pi x) / pi^2.
  const Domain<1> bar;
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
  {
    StaticProblem<1> problem;
    if (right == BoundaryKind::neumann)
      problem.boundary[1] = {BoundaryKind::neumann, -1.0 / std::acos(-1.0)};
    for (unsigned int p = 1; p <= 3; ++p)
    {
      std::vector<double> errors;
      const std::vector<unsigned int> meshes = {8, 16, 32, 64};
      for (const unsigned int n_elements : meshes)
        errors.push_back(testing::fem_static(bar, elements(p, n_elements), problem).error_l2);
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
  StaticProblem<1>::declare_parameters(prm);
  prm.enter_subsection("Static problem");
  prm.set("Left condition", "neumann");
  prm.set("Right condition", "neumann");
  prm.leave_subsection();
  try
  {
    StaticProblem<1>::from_parameters(prm, Domain<1>());
    FAIL() << "a neumann-neumann problem was accepted";
  }
  catch (const InputError& error)
  {
    EXPECT_NE(std::string(error.what()).find("not unique"), std::string::npos) << error.what();
  }
}
} // namespace
} // namespace sphfem

#include "spectrum_helpers.h"

#include <sphfem/core/domain.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/highest_eigenvalue.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

/// The reported error bound holds: a symmetric pair's Ritz value lies below the largest
/// eigenvalue, by at most the bound.
void expect_honest(const HighestEigenvalue& highest,
                   const double reference,
                   const std::string& name)
{
  const double value = highest.value.real();
  EXPECT_LE(value, reference * (1 + 1e-12)) << name;
  EXPECT_LE(reference - value, highest.error_bound + 1e-12 * reference) << name;
  EXPECT_GE(highest.upper_bound, reference * (1 - 1e-12)) << name;
}

class HighestOfABar : public ::testing::TestWithParam<unsigned int>
{
};

TEST_P(HighestOfABar, HundredThousandElementsOfDegreePArePinnedDownTo1e7)
{
  // The case that lost whole runs: the top of a fine uniform mesh is a dense cluster, and the
  // largest element eigenvalue (Irons and Treharne) bounds it from above to O(1/N^2).
  const unsigned int p = GetParam();
  const Domain<1> bar;
  for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
  {
    const std::string name = "FE_Q(" + std::to_string(p) + "), " + mass_matrix_names().name(mass);
    const unsigned int n_elements = 100000 / p;
    const HighestEigenvalue highest = highest_eigenvalue(
        FiniteElementModel<1>(bar, testing::fe_settings(p, mass, n_elements)).eigenproblem());
    EXPECT_TRUE(highest.converged) << name;
    EXPECT_LE(highest.error_bound, HighestEigenvalue::relative_tolerance * highest.value.real())
        << name;
    // The bound is attained as N grows: within 1e-8 at 1e5 DoFs.
    EXPECT_LT((highest.upper_bound - highest.value.real()) / highest.upper_bound, 1e-8) << name;
    if (p == 1)
    {
      // Formulas section 6 at the last mode, theta = (N - 1) pi / N.
      const double theta = (n_elements - 1) * pi / n_elements, h = 1.0 / n_elements;
      const double exact = mass == MassMatrix::consistent
                               ? 6 * (1 - std::cos(theta)) / (2 + std::cos(theta)) / (h * h)
                               : 4 * std::pow(std::sin(theta / 2), 2) / (h * h);
      expect_honest(highest, exact, name);
      EXPECT_NEAR(highest.value.real() / exact, 1.0, 1e-9) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(, HighestOfABar, ::testing::Values(1u, 2u, 3u, 4u));

class HighestOfASquare : public ::testing::TestWithParam<std::tuple<unsigned int, MassMatrix>>
{
};

TEST_P(HighestOfASquare, HundredThousandDofsGiveTheEigenvalueOrAnHonestBound)
{
  const auto [p, mass] = GetParam();
  const std::string name = "FE_Q(" + std::to_string(p) + "), " + mass_matrix_names().name(mass);
  const Domain<2> square;
  const unsigned int cells = 316 / p;
  const HighestEigenvalue highest = highest_eigenvalue(
      FiniteElementModel<2>(square, testing::fe_settings(p, mass, cells)).eigenproblem());
  EXPECT_LE(highest.value.real(), highest.upper_bound) << name;
  if (mass == MassMatrix::lumped)
  {
    // Its K and M come from different quadratures: no tensor-sum reference.
    EXPECT_TRUE(highest.converged) << name;
    return;
  }
  // The tensor-sum identity (formulas section 8): twice the highest eigenvalue of the edge.
  Domain<1> edge;
  const HighestEigenvalue along = highest_eigenvalue(
      FiniteElementModel<1>(edge, testing::fe_settings(p, mass, cells)).eigenproblem());
  ASSERT_TRUE(along.converged);
  const double reference = 2 * along.value.real();
  expect_honest(highest, reference, name);
  if (highest.converged)
    EXPECT_NEAR(highest.value.real() / reference, 1.0, 2e-7) << name;
  else
    // Consistent mass in 2D: every Lanczos step needs a solve with M, and the budget leaves the
    // dense cluster at the top unresolved; the bound is what a run reports then.
    EXPECT_LT(highest.error_bound / reference, 1e-3) << name;
}

TEST(HighestEigenvalueBound, TheSquaresElementBoundIsAStableStepNearTheCriticalOne)
{
  // Formulas section 8: on the fixed unit square of N x N cells, h = 1 / N, lumped FE_Q(1)
  // has the largest element eigenvalue 4 / h^2 and the largest eigenvalue
  // (4 / h^2) (1 - sin^2(pi h) / 3); consistent FE_Q(1) 24 / h^2 and twice the edge's largest,
  // 12 (1 - cos theta) / (2 + cos theta) / h^2 at theta = (N - 1) pi / N.
  const unsigned int cells = 120;
  const double h = 1.0 / cells, theta = (cells - 1) * pi / cells;
  const Domain<2> square;
  for (const MassMatrix mass : {MassMatrix::lumped, MassMatrix::consistent})
  {
    const std::string name = mass_matrix_names().name(mass);
    const bool lumped = mass == MassMatrix::lumped;
    const double element_bound = (lumped ? 4.0 : 24.0) / (h * h);
    const double exact = lumped ? 4 * (1 - std::pow(std::sin(pi * h), 2) / 3) / (h * h)
                                : 12 * (1 - std::cos(theta)) / (2 + std::cos(theta)) / (h * h);
    const MatrixPair problem =
        FiniteElementModel<2>(square, testing::fe_settings(1, mass, cells)).eigenproblem();
    ASSERT_GT(problem.size(), HighestEigenvalue::automatic_iteration_size) << name;
    for (const auto how : {HighestEigenvalueMethod::bound, HighestEigenvalueMethod::automatic})
    {
      const HighestEigenvalue highest = highest_eigenvalue(problem, how);
      EXPECT_TRUE(highest.is_upper_bound) << name;
      EXPECT_NEAR(highest.value.real() / element_bound, 1.0, 1e-12) << name;
      EXPECT_EQ(highest.value.real(), highest.upper_bound) << name;
      // The largest eigenvalue lies in [value - error_bound, value].
      EXPECT_LE(exact, highest.value.real()) << name;
      EXPECT_GE(exact, highest.value.real() - highest.error_bound * (1 + 1e-12)) << name;
      if (how == HighestEigenvalueMethod::bound || !lumped)
        // No iteration: the diagonal's quotient, a_ii / m_ii, is the lower end: 8/3 over
        // h^2 lumped, over 4 h^2 / 9 consistent.
        EXPECT_NEAR((highest.value.real() - highest.error_bound) * h * h, lumped ? 8.0 / 3 : 6.0,
                    1e-9)
            << name;
      else
        // Three restarts of Lanczos (no solve with a lumped mass) get within 1e-3.
        EXPECT_LT(highest.error_bound / highest.value.real(), 1e-3) << name;
    }
  }
}

TEST(HighestEigenvalueBound, AutomaticIteratesOnSmallProblems)
{
  const MatrixPair problem =
      FiniteElementModel<2>(Domain<2>(), testing::fe_settings(1, MassMatrix::lumped, 40))
          .eigenproblem();
  ASSERT_LE(problem.size(), HighestEigenvalue::automatic_iteration_size);
  const HighestEigenvalue automatic =
      highest_eigenvalue(problem, HighestEigenvalueMethod::automatic);
  const HighestEigenvalue iteration = highest_eigenvalue(problem);
  EXPECT_FALSE(automatic.is_upper_bound);
  EXPECT_TRUE(automatic.converged);
  EXPECT_EQ(automatic.value, iteration.value);
  EXPECT_EQ(automatic.method, iteration.method);
}

INSTANTIATE_TEST_SUITE_P(,
                         HighestOfASquare,
                         ::testing::Combine(::testing::Values(1u, 2u),
                                            ::testing::Values(MassMatrix::consistent,
                                                              MassMatrix::lumped,
                                                              MassMatrix::spectral_element)),
                         [](const auto& info) {
                           return "FE_Q" + std::to_string(std::get<0>(info.param)) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param)));
                         });
} // namespace
} // namespace sphfem

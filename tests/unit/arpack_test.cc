#include "spectrum_helpers.h"

#include <sphfem/core/boundary_condition.h>
#include <sphfem/core/method.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/shifted_inverse.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

/// The shift that asks for the lowest modes: below every eigenvalue of a stable method.
double lowest_shift(const Domain<1>& bar)
{
  return -0.5 * std::pow(bar.exact_spectrum().wavenumber(1), 2);
}

/// ARPACK's `count` eigenvalues nearest `shift` against the dense solver's.
void expect_agreement(const DiscreteProblem<1>& problem,
                      const double shift,
                      const unsigned int count,
                      const std::string& name)
{
  const auto partial = arpack_eigenpairs(problem, count, shift).values;
  auto all = compute_all_eigenvalues(problem);
  const auto distance = [&](const std::complex<double> lambda) { return std::abs(lambda - shift); };
  std::stable_sort(all.begin(), all.end(),
                   [&](const auto& a, const auto& b) { return distance(a) < distance(b); });
  ASSERT_EQ(partial.size(), count) << name;

  // Both solvers are backward stable: they fix an eigenvalue to about eps ||A|| absolutely.
  // Above that the agreement is 1e-9 relative; near-zero-energy modes of some kinds
  // (|lambda| of 1e-12 to 1e-5) are determined only to that round-off.
  const double round_off = 100 * std::numeric_limits<double>::epsilon() * infinity_norm(problem.A);
  const auto agree = [&](const std::complex<double> a, const std::complex<double> b) {
    return std::abs(a - b) <= std::max(1e-9 * std::abs(b), round_off);
  };

  // Every ARPACK eigenvalue is one of the dense ones and among those nearest the shift ...
  for (const auto& lambda : partial)
  {
    const auto nearest =
        *std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
          return std::abs(a - lambda) < std::abs(b - lambda);
        });
    EXPECT_TRUE(agree(lambda, nearest)) << name << ": " << lambda << " against " << nearest;
    EXPECT_LE(distance(lambda), distance(all[count - 1]) * (1 + 1e-4)) << name << ": " << lambda;
  }
  // ... and where the count nearest are not tied with the next ones (classical SPH has a
  // cluster of hundreds of zero-energy modes at nearly the same distance from the shift,
  // among which a Krylov method may pick others), they are exactly the dense ones.
  if (distance(all[count]) > distance(all[count - 1]) * (1 + 1e-4))
    for (unsigned int k = 0; k < count; ++k)
      EXPECT_TRUE(std::any_of(partial.begin(), partial.end(),
                              [&](const auto& lambda) { return agree(lambda, all[k]); }))
          << name << ": ARPACK missed " << all[k];
  else
    EXPECT_EQ(name, "sph-classical") << "a tie at the boundary of the wanted set";
}

TEST(Arpack, LowestModesOfFiniteElementsAgreeWithTheDenseSolver)
{
  const Domain<1> bar;
  for (unsigned int p = 1; p <= 3; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      const auto problem =
          FiniteElementModel<1>(bar, testing::fe_settings(p, mass, 400 / p)).eigenproblem();
      expect_agreement(problem, lowest_shift(bar), 20, "FE_Q(" + std::to_string(p) + ")");
    }
}

TEST(Arpack, LowestModesOfEveryKindBesideFeQAgreeWithTheDenseSolver)
{
  const Domain<1> bar;
  for (const auto& [name, kind] : MethodRegistry<1>::entries())
  {
    if (name == "fem")
      continue;
    expect_agreement(create_method<1>(name)->eigenproblem(bar, 400), lowest_shift(bar), 20, name);
  }
}

TEST(Arpack, SolvesTakeASecondBlasThreadOnlyOnWideLargeFactors)
{
  // A 2D mesh's factor is narrow (about 50 entries a column), a small 3D one small; 3D FE_Q(2)
  // elasticity on 10^3 cells has about 500 entries a column, 1.3e7 in all.
  const Domain<2> square;
  const Domain<3> cube;
  Domain<3> roller_cube;
  roller_cube.conditions.assign(6, BoundaryCondition::roller);
  roller_cube.equation = make_elasticity<3>(1.0, 0.3);
  const auto narrow =
      FiniteElementModel<2>(square, testing::fe_settings(1, MassMatrix::consistent, 200))
          .eigenproblem();
  const auto small =
      FiniteElementModel<3>(cube, testing::fe_settings(2, MassMatrix::consistent, 10))
          .eigenproblem();
  const auto wide =
      FiniteElementModel<3>(roller_cube, testing::fe_settings(2, MassMatrix::consistent, 10))
          .eigenproblem();
  const ShiftedInverse narrow_inverse(narrow, -1.0), small_inverse(small, -1.0),
      wide_inverse(wide, -1.0);
  EXPECT_EQ(narrow_inverse.factorisation(), "CHOLMOD");
  EXPECT_TRUE(narrow_inverse.solves_on_one_blas_thread());
  EXPECT_TRUE(small_inverse.solves_on_one_blas_thread());
  EXPECT_EQ(wide_inverse.factorisation(), "CHOLMOD");
  EXPECT_FALSE(wide_inverse.solves_on_one_blas_thread());
}

TEST(Arpack, HighestEigenvalueIsTheDenseSolversLargest)
{
  const Domain<1> bar;
  std::vector<std::pair<std::string, DiscreteProblem<1>>> problems;
  for (unsigned int p = 1; p <= 3; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
      problems.emplace_back(
          "FE_Q(" + std::to_string(p) + ")",
          FiniteElementModel<1>(bar, testing::fe_settings(p, mass, 400 / p)).eigenproblem());
  for (const auto& [name, kind] : MethodRegistry<1>::entries())
    if (name != "fem")
      problems.emplace_back(name, create_method<1>(name)->eigenproblem(bar, 400));
  for (const auto& [name, problem] : problems)
  {
    double largest = 0.0;
    for (const auto& lambda : compute_all_eigenvalues(problem))
      largest = std::max(largest, std::abs(lambda));
    EXPECT_GE(eigenvalue_upper_bound(problem), largest) << name;
    const HighestEigenvalue highest = highest_eigenvalue(problem);
    // A symmetric pair's estimate is pinned down; a non-symmetric operator's residual can stay
    // above 1e-7 (a cluster at the top, non-normality) while the value is accurate.
    if (problem.symmetric)
    {
      EXPECT_TRUE(highest.converged) << name;
    }
    EXPECT_NEAR(std::abs(highest.value), largest, 1e-7 * largest) << name;
    EXPECT_LE(std::abs(std::abs(highest.value) - largest),
              std::max(highest.error_bound, 1e-13 * largest))
        << name << ": the error bound holds";
  }
}

TEST(Arpack, HundredThousandLinearElementsRecoverTheClosedForm)
{
  const Domain<1> bar;
  const unsigned int n_elements = 100000;
  const auto problem =
      FiniteElementModel<1>(bar, testing::fe_settings(1, MassMatrix::consistent, n_elements))
          .eigenproblem();
  const auto lowest = arpack_eigenpairs(problem, 20, lowest_shift(bar));
  ASSERT_EQ(lowest.values.size(), 20u);
  // omega_h^2 / c^2 = 6 (1 - cos theta) / (h^2 (2 + cos theta)), formulas section 6.
  const auto closed_form = [&](const unsigned int n) {
    const double theta = n * pi / n_elements;
    return 6 * (1 - std::cos(theta)) / (2 + std::cos(theta)) * std::pow(n_elements, 2);
  };
  const double lambda_max = closed_form(n_elements - 1);
  for (unsigned int n = 1; n <= 20; ++n)
  {
    // In double precision lambda_n is determined to eps lambda_max (the stiffness matrix
    // differences nodal values 1e5 times closer than their size): 3e-6 relative for mode 1.
    const double round_off =
        10 * std::numeric_limits<double>::epsilon() * lambda_max / closed_form(n);
    EXPECT_NEAR(lowest.values[n - 1].real() / closed_form(n), 1.0, round_off) << "mode " << n;
  }
  EXPECT_NEAR(std::abs(highest_eigenvalue(problem).value) / lambda_max, 1.0, 1e-8);
}
} // namespace
} // namespace sphfem

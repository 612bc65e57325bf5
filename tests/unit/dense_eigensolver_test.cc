#include <sphfem/core/discrete_problem.h>
#include <sphfem/solvers/dense_eigensolver.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
/// A problem with a full n x n pattern and entries from `entry(i, j)`.
template <typename Entry>
DiscreteProblem<1> dense_problem(const unsigned int n, const Entry& entry)
{
  DiscreteProblem<1> problem;
  dealii::DynamicSparsityPattern dsp(n, n);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j)
      dsp.add(i, j);
  problem.patterns = {std::make_shared<dealii::SparsityPattern>()};
  problem.patterns[0]->copy_from(dsp);
  problem.A.reinit(*problem.patterns[0]);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j)
      problem.A.set(i, j, entry(i, j));
  problem.coordinates.assign(n, dealii::Point<1>());
  return problem;
}

TEST(DenseEigensolver, GeneralSolverKeepsComplexPairsSortedByRealPart)
{
  // Blocks [a -b; b a] have eigenvalues a +- i b; the diagonal ones are real.
  const double a[] = {3.0, -1.0};
  const double b[] = {2.0, 0.5};
  const auto problem = dense_problem(5, [&](unsigned int i, unsigned int j) {
    if (i < 4 && j < 4 && i / 2 == j / 2)
      return i == j ? a[i / 2] : (i < j ? -b[i / 2] : b[i / 2]);
    return i == 4 && j == 4 ? 1.5 : 0.0;
  });
  const auto eigenvalues = compute_all_eigenvalues(problem);
  ASSERT_EQ(eigenvalues.size(), 5u);
  EXPECT_NEAR(eigenvalues[0].real(), -1.0, 1e-14);
  EXPECT_NEAR(std::abs(eigenvalues[0].imag()), 0.5, 1e-14);
  EXPECT_NEAR(eigenvalues[1].imag(), -eigenvalues[0].imag(), 1e-14);
  EXPECT_NEAR(eigenvalues[2].real(), 1.5, 1e-14);
  EXPECT_EQ(eigenvalues[2].imag(), 0.0);
  EXPECT_NEAR(eigenvalues[3].real(), 3.0, 1e-14);
  EXPECT_NEAR(std::abs(eigenvalues[4].imag()), 2.0, 1e-14);
}

TEST(DenseEigensolver, SymmetricGeneralisedSolverMatchesTwoByTwoClosedForm)
{
  // A = [2 -1; -1 2], B = diag(1, 3): det(A - l B) = 3 l^2 - 8 l + 3 = 0.
  auto problem =
      dense_problem(2, [](unsigned int i, unsigned int j) { return i == j ? 2.0 : -1.0; });
  problem.B.reinit(*problem.patterns[0]);
  problem.B.set(0, 0, 1.0);
  problem.B.set(1, 1, 3.0);
  problem.symmetric = true;
  const auto eigenvalues = compute_all_eigenvalues(problem);
  ASSERT_EQ(eigenvalues.size(), 2u);
  EXPECT_NEAR(eigenvalues[0].real(), (4.0 - std::sqrt(7.0)) / 3.0, 1e-14);
  EXPECT_NEAR(eigenvalues[1].real(), (4.0 + std::sqrt(7.0)) / 3.0, 1e-14);
}
} // namespace
} // namespace sphfem

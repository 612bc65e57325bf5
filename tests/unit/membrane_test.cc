#include "spectrum_helpers.h"

#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/sparse_direct_solver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
namespace
{
using Condition = BoundaryCondition;
constexpr Condition fixed = Condition::fixed;
constexpr Condition free = Condition::free;

template <int dim>
Domain<dim> box(const std::vector<double>& lengths, const std::vector<Condition>& faces)
{
  Domain<dim> domain;
  std::copy(lengths.begin(), lengths.end(), domain.edge_lengths.begin());
  domain.conditions = faces;
  return domain;
}

FiniteElementSettings settings(const unsigned int p, const MassMatrix mass, const unsigned int n)
{
  return testing::fe_settings(p, mass, n);
}

/// The eigenvalues of the same element along each edge of the box, with the edge's end
/// conditions and as many cells as the box mesh has along it.
template <int dim>
std::vector<std::vector<double>> edge_eigenvalues(const Domain<dim>& domain,
                                                  const FiniteElementSettings& s)
{
  std::vector<std::vector<double>> edges;
  for (unsigned int d = 0; d < dim; ++d)
  {
    Domain<1> edge;
    edge.edge_lengths[0] = domain.edge_lengths[d];
    edge.conditions = {domain.conditions[2 * d], domain.conditions[2 * d + 1]};
    FiniteElementSettings along = s;
    along.resolution = std::lround(s.resolution * domain.edge_lengths[d] / domain.edge_lengths[0]);
    edges.push_back(testing::sorted_fe_eigenvalues(edge, along));
  }
  return edges;
}

/// Every sum lambda_1(m_1) + ... + lambda_d(m_d), sorted.
std::vector<double> tensor_sums(const std::vector<std::vector<double>>& edges)
{
  std::vector<double> sums = {0.0};
  for (const auto& edge : edges)
  {
    std::vector<double> next;
    for (const double sum : sums)
      for (const double lambda : edge)
        next.push_back(sum + lambda);
    sums = std::move(next);
  }
  std::sort(sums.begin(), sums.end());
  return sums;
}

/// max_k |a_k - b_k| / largest.
double largest_relative_difference(const std::vector<double>& a, const std::vector<double>& b)
{
  double difference = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
    difference = std::max(difference, std::abs(a[k] - b[k]));
  return difference / std::max(std::abs(a.back()), std::abs(b.back()));
}

TEST(TensorSumIdentity, EveryEigenvalueOfFeqOnABoxIsASumOfEdgeEigenvalues)
{
  // Formulas section 8: with K and M from the same tensor-product quadrature, K is a sum of
  // Kronecker products of the edges' K and M, and M the product of their M.
  const std::vector<std::vector<Condition>> cases = {
      {fixed, fixed, fixed, fixed}, {free, free, free, free}, {fixed, free, free, fixed}};
  for (const auto& faces : cases)
    for (unsigned int p = 1; p <= 3; ++p)
      for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::spectral_element})
      {
        const Domain<2> domain = box<2>({1.0, 1.5}, faces);
        const FiniteElementSettings s = settings(p, mass, 4);
        const auto computed = testing::sorted_fe_eigenvalues(domain, s);
        const auto sums = tensor_sums(edge_eigenvalues(domain, s));
        ASSERT_EQ(computed.size(), sums.size()) << domain.boundary_description() << ", p " << p;
        for (std::size_t k = 0; k < computed.size(); ++k)
          EXPECT_NEAR(computed[k], sums[k], 1e-10 * std::max(1.0, sums[k]))
              << domain.boundary_description() << ", p = " << p << ", "
              << mass_matrix_names().name(mass) << ", eigenvalue " << k;
      }
}

TEST(TensorSumIdentity, HoldsInThreeDimensions)
{
  for (const auto& faces : std::vector<std::vector<Condition>>{
           {fixed, fixed, fixed, fixed, fixed, fixed}, {fixed, free, free, fixed, fixed, free}})
    for (unsigned int p = 1; p <= 2; ++p)
      for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::spectral_element})
      {
        const Domain<3> domain = box<3>({1.0, 1.0, 1.5}, faces);
        const FiniteElementSettings s = settings(p, mass, 2);
        const auto computed = testing::sorted_fe_eigenvalues(domain, s);
        const auto sums = tensor_sums(edge_eigenvalues(domain, s));
        ASSERT_EQ(computed.size(), sums.size());
        EXPECT_LT(largest_relative_difference(computed, sums), 1e-10)
            << domain.boundary_description() << ", p = " << p;
      }
}

TEST(TensorSumIdentity, FailsForLumpedMassWhoseStiffnessHasTheConsistentEdgeMass)
{
  // K by Gauss carries the consistent 1D mass across each edge, M by Gauss-Lobatto the lumped
  // one: the three mass choices are really different.
  const Domain<2> domain = box<2>({1.0, 1.0}, {fixed, fixed, fixed, fixed});
  const FiniteElementSettings s = settings(2, MassMatrix::lumped, 4);
  const auto computed = testing::sorted_fe_eigenvalues(domain, s);
  const auto sums = tensor_sums(edge_eigenvalues(domain, s));
  ASSERT_EQ(computed.size(), sums.size());
  EXPECT_GT(largest_relative_difference(computed, sums), 0.01);
}

TEST(Membrane, FixedDofsAreEliminatedSoModesEqualFreeDofs)
{
  // FE_Q(2) with n cells per edge has 2n + 1 nodes per edge.
  const unsigned int n = 5, nodes = 2 * n + 1;
  const auto count = [&](const std::vector<Condition>& faces) {
    return FiniteElementModel<2>(box<2>({1.0, 1.0}, faces), settings(2, MassMatrix::consistent, n))
        .eigenproblem()
        .size();
  };
  EXPECT_EQ(count({fixed, fixed, fixed, fixed}), (nodes - 2) * (nodes - 2));
  EXPECT_EQ(count({free, free, free, free}), nodes * nodes);
  EXPECT_EQ(count({fixed, free, free, free}), (nodes - 1) * nodes);
  // No spurious eigenvalue from a constrained row: the lowest one is the exact 2 pi^2.
  const Domain<2> square = box<2>({1.0, 1.0}, {fixed, fixed, fixed, fixed});
  EXPECT_NEAR(
      testing::sorted_fe_eigenvalues(square, settings(2, MassMatrix::consistent, n)).front(),
      2 * std::pow(dealii::numbers::PI, 2), 1e-3 * 2 * std::pow(dealii::numbers::PI, 2));
}

/// omega_h / omega of the exact modes `modes` (numbers from 1), identified by shape.
template <int dim>
std::vector<double> matched_ratios(const Domain<dim>& domain,
                                   const FiniteElementSettings& s,
                                   const std::vector<unsigned int>& modes)
{
  const DiscreteProblem<dim> problem = FiniteElementModel<dim>(domain, s).eigenproblem();
  Eigenpairs pairs = compute_eigenpairs(problem, true);
  const auto spectrum = matched_frequency_ratio_spectrum(
      domain.exact_spectrum(), problem.coordinates, problem.components, pairs, ModeMatching());
  std::vector<double> ratios;
  for (const unsigned int n : modes)
  {
    double ratio = std::numeric_limits<double>::quiet_NaN();
    for (const auto& mode : spectrum.modes)
      if (!mode.spurious && mode.n == n)
        ratio = mode.omega_ratio;
    ratios.push_back(ratio);
  }
  return ratios;
}

TEST(Membrane, SmoothModesConvergeAtTwiceTheDegree)
{
  // Mode 1 (1, 1) and mode 3, the second of the degenerate pair (1, 2), (2, 1).
  const Domain<2> square = box<2>({1.0, 1.0}, {fixed, fixed, fixed, fixed});
  for (unsigned int p = 1; p <= 3; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      const auto coarse = matched_ratios(square, settings(p, mass, 12 / p), {1, 3});
      const auto fine = matched_ratios(square, settings(p, mass, 24 / p), {1, 3});
      for (unsigned int m = 0; m < 2; ++m)
      {
        const double rate = std::log2(std::abs(coarse[m] - 1) / std::abs(fine[m] - 1));
        EXPECT_NEAR(rate, 2.0 * p, 0.25) << "p = " << p << ", " << mass_matrix_names().name(mass)
                                         << ", mode " << (m == 0 ? 1 : 3);
        // Consistent mass from above, lumped from below.
        EXPECT_EQ(fine[m] > 1.0, mass == MassMatrix::consistent);
      }
    }
}

TEST(Membrane, CurvedDiscConvergesAtTwiceTheDegree)
{
  // The mapping of degree p follows the spherical manifold: without it the polygonal boundary
  // would hold the rate at 2.
  Domain<2> disc;
  disc.shape = Shape::ball;
  disc.conditions = {fixed};
  for (unsigned int p = 1; p <= 2; ++p)
  {
    // Refinements 2 and 3 for FE_Q(1), 1 and 2 for FE_Q(2): 73 and 305 DoFs.
    const unsigned int refinements = 3 - p;
    const auto coarse =
        matched_ratios(disc, settings(p, MassMatrix::consistent, refinements), {1, 2});
    const auto fine =
        matched_ratios(disc, settings(p, MassMatrix::consistent, refinements + 1), {1, 2});
    for (unsigned int m = 0; m < 2; ++m)
      EXPECT_NEAR(std::log2(std::abs(coarse[m] - 1) / std::abs(fine[m] - 1)), 2.0 * p, 0.3)
          << "p = " << p << ", mode " << m + 1;
  }
}

TEST(Membrane, LShapeFirstEigenvalueConvergesAtFourThirdsTheThirdAtTwiceTheDegree)
{
  // Sorted ordering: no exact shapes. The singular first eigenfunction (r^(2/3)) holds lambda_1
  // at h^(4/3) for every p; lambda_3 = 2 pi^2 is smooth.
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  l_shape.conditions = {fixed};
  const ExactSpectrum<2>& exact = l_shape.exact_spectrum();
  const auto error = [&](const unsigned int p, const unsigned int n, const unsigned int mode) {
    const auto problem =
        FiniteElementModel<2>(l_shape, settings(p, MassMatrix::consistent, n)).eigenproblem();
    const auto lowest = arpack_eigenpairs(problem, 5, -5.0).values;
    return lowest[mode - 1].real() / std::pow(exact.wavenumber(mode), 2) - 1.0;
  };
  for (unsigned int p = 2; p <= 3; ++p)
    EXPECT_NEAR(std::log2(error(p, 16, 1) / error(p, 32, 1)), 4.0 / 3.0, 0.05) << "p = " << p;
  for (unsigned int p = 1; p <= 2; ++p)
    EXPECT_NEAR(std::log2(error(p, 16, 3) / error(p, 32, 3)), 2.0 * p, 0.15) << "p = " << p;
}

TEST(Membrane, StaticProblemConvergesAtPPlusOneInL2AndPInH1)
{
  // u = sin(pi x) sin(pi y), Dirichlet on the whole boundary and Neumann on two sides.
  const Domain<2> square = box<2>({1.0, 1.0}, {fixed, fixed, fixed, fixed});
  for (const std::vector<BoundaryKind>& kinds :
       {std::vector<BoundaryKind>(4, BoundaryKind::dirichlet),
        {BoundaryKind::dirichlet, BoundaryKind::neumann, BoundaryKind::dirichlet,
         BoundaryKind::neumann}})
  {
    StaticProblem<2> problem;
    for (unsigned int part = 0; part < 4; ++part)
      problem.boundary[part].kind = kinds[part];
    for (unsigned int p = 1; p <= 3; ++p)
    {
      const auto solve = [&](const unsigned int n) {
        const StaticSystem<2> system =
            FiniteElementModel<2>(square, settings(p, MassMatrix::consistent, n))
                .static_system(problem);
        return system.evaluate(solve_sparse_direct(system.system, system.rhs));
      };
      const StaticSolution<2> coarse = solve(8), fine = solve(16);
      EXPECT_NEAR(std::log2(coarse.error_l2 / fine.error_l2), p + 1.0, 0.1)
          << "p = " << p << ", " << problem.case_name();
      EXPECT_NEAR(std::log2(coarse.error_h1 / fine.error_h1), double(p), 0.1)
          << "p = " << p << ", " << problem.case_name();
    }
  }
}

TEST(Membrane, RepeatedEigenvaluesOfTheCubeAreAllFoundByArpack)
{
  // 14 pi^2 has multiplicity six (the permutations of (1, 2, 3)); one Lanczos run may miss a
  // copy, the deflated reruns find it.
  const Domain<3> cube = box<3>({1.0, 1.0, 1.0}, std::vector<Condition>(6, fixed));
  const auto problem =
      FiniteElementModel<3>(cube, settings(1, MassMatrix::consistent, 12)).eigenproblem();
  Eigenpairs pairs = arpack_eigenpairs(problem, 20, -15.0);
  const auto spectrum =
      matched_frequency_ratio_spectrum(cube.exact_spectrum(), problem.coordinates,
                                       problem.components, pairs, ModeMatching(), problem.size());
  std::vector<unsigned int> numbers;
  for (const auto& mode : spectrum.modes)
  {
    EXPECT_FALSE(mode.spurious);
    numbers.push_back(mode.n);
  }
  std::sort(numbers.begin(), numbers.end());
  for (unsigned int n = 1; n <= 20; ++n)
    EXPECT_EQ(numbers[n - 1], n);
}

TEST(Membrane, LumpedMassSharesDiscreteEigenvaluesAcrossExactModesWithoutSpuriousModes)
{
  // lambda_h(m) + lambda_h(n) of lumped Q1 coincides for pairs of different exact eigenvalue;
  // the eigenvectors of such a group are turned towards the exact shapes before matching.
  const Domain<2> square = box<2>({1.0, 1.0}, {fixed, fixed, fixed, fixed});
  const auto problem =
      FiniteElementModel<2>(square, settings(1, MassMatrix::lumped, 24)).eigenproblem();
  Eigenpairs pairs = compute_eigenpairs(problem, true);
  const auto spectrum = matched_frequency_ratio_spectrum(
      square.exact_spectrum(), problem.coordinates, problem.components, pairs, ModeMatching());
  ASSERT_EQ(spectrum.n_modes(), 23u * 23u);
  for (const auto& mode : spectrum.modes)
  {
    EXPECT_FALSE(mode.spurious) << "mode " << mode.n << ", lambda " << mode.lambda;
    EXPECT_GT(mode.mac, 0.999) << "mode " << mode.n;
  }
}
} // namespace
} // namespace sphfem

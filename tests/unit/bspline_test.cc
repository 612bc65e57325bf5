#include "spectrum_helpers.h"

#include <sphfem/core/input_error.h>
#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/method.h>
#include <sphfem/fem/bspline_basis.h>
#include <sphfem/fem/spline_bar.h>
#include <sphfem/fem/spline_box.h>
#include <sphfem/fem/spline_field_output.h>
#include <sphfem/fem/spline_space.h>
#include <sphfem/solvers/matrix_tools.h>

#include <deal.II/base/function.h>
#include <deal.II/base/function_parser.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace sphfem
{
namespace
{
using testing::fe_settings;
using testing::fem_spectrum;

const double pi = std::acos(-1.0);

/// omega_h / omega of every mode of the fixed-fixed unit bar, in increasing order.
std::vector<double> fixed_fixed_ratios(const unsigned int degree,
                                       const unsigned int continuity,
                                       const unsigned int n_elements,
                                       const bool lumped,
                                       const bool remove_outliers = false)
{
  const SplineSpace space(BsplineBasis(degree, continuity, n_elements, 1.0), true, true,
                          remove_outliers);
  const FrequencyRatioSpectrum spectrum = frequency_ratio_spectrum(
      Domain<1>().exact_spectrum(), compute_all_eigenvalues(spline_matrices(space, lumped)));
  std::vector<double> ratios;
  for (const auto& mode : spectrum.modes)
    ratios.push_back(mode.omega_ratio);
  return ratios;
}

TEST(Bspline, RefusesADegreeZeroAndAContinuityOfDegreeP)
{
  EXPECT_THROW(BsplineBasis(0, 0, 4, 1.0), std::invalid_argument);
  EXPECT_THROW(BsplineBasis(3, 3, 4, 1.0), std::invalid_argument);
  EXPECT_THROW(BsplineBasis(2, 1, 0, 1.0), std::invalid_argument);
}

TEST(Bspline, CountsItsFunctions)
{
  // (p + 1) + (elements - 1)(p - k): n + p for smooth splines, n p + 1 for C^0.
  EXPECT_EQ(BsplineBasis(3, 2, 10, 1.0).n_functions(), 13u);
  EXPECT_EQ(BsplineBasis(3, 0, 10, 1.0).n_functions(), 31u);
  EXPECT_EQ(BsplineBasis(4, 1, 10, 1.0).n_functions(), 32u);
}

// Partition of unity and linear precision, x = sum_i g_i N_i(x) with the Greville abscissae
// g_i, and so sum_i g_i N_i' = 1 and sum_i g_i N_i'' = 0, for every degree and continuity.
TEST(Bspline, ReproducesConstantsAndLinearFunctionsWithTheirDerivatives)
{
  std::vector<double> values;
  for (unsigned int p = 1; p <= 8; ++p)
    for (unsigned int k = 0; k < p; ++k)
    {
      const BsplineBasis basis(p, k, 7, 2.5);
      const std::vector<double> greville = basis.greville_abscissae();
      for (unsigned int e = 0; e < basis.n_elements(); ++e)
        for (const double t : {0.0, 0.13, 0.5, 0.87, 1.0})
        {
          const double x = basis.element_start(e) + t * basis.element_length();
          basis.evaluate(e, x, 2, values);
          double sum[3] = {0.0, 0.0, 0.0}, linear[3] = {0.0, 0.0, 0.0};
          for (unsigned int d = 0; d < 3; ++d)
            for (unsigned int a = 0; a <= p; ++a)
            {
              sum[d] += values[d * (p + 1) + a];
              linear[d] += greville[basis.first_function(e) + a] * values[d * (p + 1) + a];
            }
          const std::string where = "p = " + std::to_string(p) + ", k = " + std::to_string(k) +
                                    ", x = " + std::to_string(x);
          EXPECT_NEAR(sum[0], 1.0, 1e-14) << where;
          EXPECT_NEAR(linear[0], x, 1e-13) << where;
          EXPECT_NEAR(linear[1], 1.0, 1e-11) << where;
          if (p >= 2)
          {
            // The derivatives scale with 1 / h^d: the tolerance with them.
            const double h = basis.element_length();
            EXPECT_NEAR(sum[1] * h, 0.0, 1e-12) << where;
            EXPECT_NEAR(sum[2] * h * h, 0.0, 1e-10) << where;
            EXPECT_NEAR(linear[2] * h * h, 0.0, 1e-10) << where;
          }
          else
            EXPECT_EQ(sum[2], 0.0) << where;
        }
    }
}

TEST(Bspline, EndFunctionsAreInterpolatory)
{
  std::vector<double> values;
  for (unsigned int p = 1; p <= 8; ++p)
    for (const unsigned int e : {0u, 4u})
    {
      const BsplineBasis basis(p, p - 1, 5, 1.0);
      basis.evaluate(e, e == 0 ? 0.0 : 1.0, 0, values);
      // The end function is one there, every other one zero.
      const unsigned int end = e == 0 ? 0 : p;
      EXPECT_DOUBLE_EQ(values[end], 1.0) << "p = " << p << ", element " << e;
      for (unsigned int a = 0; a <= p; ++a)
        if (a != end)
        {
          EXPECT_EQ(values[a], 0.0) << "p = " << p << ", element " << e << ", a = " << a;
        }
    }
}

// p = 1: the hat functions, so the spectra of formulas section 6.
TEST(Bspline, LinearSplinesHaveTheSpectraOfLinearElements)
{
  const unsigned int n_elements = 40;
  for (const bool lumped : {false, true})
  {
    const std::vector<double> ratios = fixed_fixed_ratios(1, 0, n_elements, lumped);
    ASSERT_EQ(ratios.size(), n_elements - 1);
    for (unsigned int n = 1; n < n_elements; ++n)
    {
      const double theta = n * pi / n_elements;
      const double exact =
          lumped ? 2.0 * std::sin(theta / 2.0) / theta
                 : std::sqrt(6.0 * (1.0 - std::cos(theta)) / (2.0 + std::cos(theta))) / theta;
      EXPECT_NEAR(ratios[n - 1], exact, 1e-12) << "mode " << n << (lumped ? ", lumped" : "");
    }
  }
}

// C^0 splines of degree p span the FE_Q(p) space: the same consistent-mass spectrum.
TEST(Bspline, C0SplinesHaveTheSpectrumOfFeQ)
{
  for (unsigned int p = 2; p <= 5; ++p)
  {
    const std::vector<double> ratios = fixed_fixed_ratios(p, 0, 12, false);
    const FrequencyRatioSpectrum fe =
        fem_spectrum(Domain<1>(), fe_settings(p, MassMatrix::consistent, 12));
    ASSERT_EQ(ratios.size(), fe.modes.size()) << "p = " << p;
    for (std::size_t n = 0; n < ratios.size(); ++n)
      EXPECT_NEAR(ratios[n], fe.modes[n].omega_ratio, 1e-10 * fe.modes[n].omega_ratio)
          << "p = " << p << ", mode " << n + 1;
  }
}
// Maximum-continuity splines on 200 elements of the fixed-fixed bar, consistent mass: the
// bulk (n/N <= 0.9) converges, a few outliers at the top do not. The largest ratio is the
// next-to-last mode's; the last one, at n = N, is a little lower. The reference numbers are
// from an independent computation (SciPy's BSpline, Gauss quadrature, LAPACK's dsygv).
TEST(Bspline, SmoothSplineSpectraHaveABulkAndOutliersAtTheTop)
{
  struct Expected
  {
    unsigned int degree;
    double bulk_maximum, top, last;
    unsigned int above_1_1;
  };
  for (const Expected& expected : {Expected{2, 1.0636870, 1.0636870, 1.0065842, 0},
                                   Expected{3, 1.0403259, 1.2144249, 1.2083830, 2},
                                   Expected{4, 1.0295972, 1.5674075, 1.5596480, 2},
                                   Expected{5, 1.0211653, 1.9756234, 1.9658913, 4}})
  {
    const unsigned int p = expected.degree;
    const std::vector<double> ratios = fixed_fixed_ratios(p, p - 1, 200, false);
    // N + p - 2 unknowns once both end functions are eliminated.
    ASSERT_EQ(ratios.size(), 200 + p - 2);
    const std::size_t n_bulk = static_cast<std::size_t>(0.9 * ratios.size());
    const double bulk = *std::max_element(ratios.begin(), ratios.begin() + n_bulk);
    const unsigned int above =
        std::count_if(ratios.begin(), ratios.end(), [](const double r) { return r > 1.1; });
    EXPECT_NEAR(bulk, expected.bulk_maximum, 1e-6) << "p = " << p;
    EXPECT_NEAR(*std::max_element(ratios.begin(), ratios.end()), expected.top, 1e-6) << "p = " << p;
    EXPECT_NEAR(ratios.back(), expected.last, 1e-6) << "p = " << p;
    EXPECT_EQ(above, expected.above_1_1) << "p = " << p;
    // Every frequency above the exact one: consistent mass is an upper bound. A backward-stable
    // solver fixes lambda_1 only to about eps lambda_max, here eps (top N)^2 relative to it.
    const double round_off =
        10 * std::numeric_limits<double>::epsilon() * std::pow(expected.top * ratios.size(), 2);
    EXPECT_GT(*std::min_element(ratios.begin(), ratios.end()), 1.0 - round_off) << "p = " << p;
  }
}
/// omega_h / omega of the bar with both ends fixed or both free (the rigid mode aside), in
/// increasing order, and omega_max / c = sqrt(lambda_max).
struct BarSpectrum
{
  std::vector<double> ratios;
  double omega_max = 0.0;
};

BarSpectrum bar_spectrum(const unsigned int degree, const bool fixed, const bool remove_outliers)
{
  Domain<1> bar;
  if (!fixed)
    bar.conditions = {BoundaryCondition::free, BoundaryCondition::free};
  const SplineSpace space(BsplineBasis(degree, degree - 1, 200, 1.0), fixed, fixed,
                          remove_outliers);
  const auto eigenvalues = compute_all_eigenvalues(spline_matrices(space, false));
  BarSpectrum result;
  for (const auto& mode : frequency_ratio_spectrum(bar.exact_spectrum(), eigenvalues).modes)
    result.ratios.push_back(mode.omega_ratio);
  result.omega_max = std::sqrt(eigenvalues.back().real());
  return result;
}

// Quadratic smooth splines on the fixed bar sample the dispersion relation of the infinite
// uniform mesh, (omega h)^2 = 20 (1 - cos kh)(2 + cos kh) / (16 + 13 cos kh + cos^2 kh), at
// kh = n pi / elements exactly (formulas section 11); so does the free bar once u' = 0 is
// imposed at its ends.
TEST(Bspline, QuadraticSplinesSampleTheirDispersionRelation)
{
  for (const bool fixed : {true, false})
  {
    const std::vector<double> ratios = bar_spectrum(2, fixed, !fixed).ratios;
    ASSERT_EQ(ratios.size(), fixed ? 200u : 199u);
    for (unsigned int n = 1; n <= ratios.size(); ++n)
    {
      const double kh = n * pi / 200, c = std::cos(kh);
      const double exact = std::sqrt(20.0 * (1.0 - c) * (2.0 + c) / (16.0 + 13.0 * c + c * c)) / kh;
      // Mode 1's eigenvalue is 4e4 times smaller than the largest: its round-off is larger.
      EXPECT_NEAR(ratios[n - 1], exact, n == 1 ? 1e-10 : 1e-11)
          << (fixed ? "fixed" : "free") << ", mode " << n;
    }
  }
}

// The outliers go, on the fixed and on the free bar, for every degree from 3: the whole
// spectrum then lies within the bulk of the plain splines' (its largest ratio within 0.1% of
// theirs below 1.1), and omega_max falls, so that dt_crit = 2 / omega_max grows.
TEST(Bspline, OutlierRemovalBringsTheTopIntoTheBulk)
{
  for (unsigned int p = 3; p <= 8; ++p)
    for (const bool fixed : {true, false})
    {
      const BarSpectrum plain = bar_spectrum(p, fixed, false),
                        removed = bar_spectrum(p, fixed, true);
      double bulk = 0.0;
      unsigned int outliers = 0;
      for (const double r : plain.ratios)
        if (r > 1.1)
          ++outliers;
        else
          bulk = std::max(bulk, r);
      const std::string where = "p = " + std::to_string(p) + (fixed ? ", fixed" : ", free");
      ASSERT_GT(outliers, 0u) << where;
      const double top = *std::max_element(removed.ratios.begin(), removed.ratios.end());
      EXPECT_LE(top, 1.001 * bulk) << where;
      // Above the exact frequencies, to the round-off of the lowest eigenvalue (N^2 times
      // smaller than the largest).
      EXPECT_GT(*std::min_element(removed.ratios.begin(), removed.ratios.end()), 1.0 - 1e-9)
          << where;
      // Each end loses one function per condition beyond u = 0: (p - 1) / 2 of them where
      // fixed, p / 2 where free.
      EXPECT_EQ(plain.ratios.size() - removed.ratios.size(),
                fixed ? 2 * ((p - 1) / 2) : 2 * (p / 2))
          << where;
      EXPECT_GT(plain.omega_max / removed.omega_max, 1.15) << where;
    }
}

// The outliers the spectrum study reports (frequency_ratio_spectrum.h): on 200 elements of the
// fixed-fixed bar exactly the 2, 2 and 4 modes above 1.1 of p = 3, 4, 5, none for p = 2, none
// after outlier removal, none for FE_Q(p) with its optical branches, none for lumped mass.
TEST(Bspline, OutliersAreTheModesFarAboveTheBulk)
{
  const auto outliers = [](const FrequencyRatioSpectrum& spectrum) {
    const double threshold = outlier_threshold(spectrum);
    EXPECT_FALSE(std::isnan(threshold));
    return std::count_if(spectrum.modes.begin(), spectrum.modes.end(),
                         [&](const SpectrumMode& mode) { return mode.omega_ratio > threshold; });
  };
  const auto splines = [](const unsigned int p, const bool lumped, const bool remove) {
    const SplineSpace space(BsplineBasis(p, p - 1, 200, 1.0), true, true, remove);
    return frequency_ratio_spectrum(Domain<1>().exact_spectrum(),
                                    compute_all_eigenvalues(spline_matrices(space, lumped)));
  };
  const std::map<unsigned int, long> expected{{2, 0}, {3, 2}, {4, 2}, {5, 4}};
  for (const auto& [p, count] : expected)
  {
    EXPECT_EQ(outliers(splines(p, false, false)), count) << "p = " << p;
    EXPECT_EQ(outliers(splines(p, false, true)), 0) << "p = " << p << ", removed";
    EXPECT_EQ(outliers(splines(p, true, false)), 0) << "p = " << p << ", lumped";
    EXPECT_EQ(outliers(fem_spectrum(Domain<1>(), fe_settings(p, MassMatrix::consistent, 40))), 0)
        << "FE_Q(" << p << ")";
  }
  // A partial spectrum has no top to judge.
  FrequencyRatioSpectrum partial = splines(3, false, false);
  partial.modes.resize(20);
  EXPECT_TRUE(std::isnan(outlier_threshold(partial)));
}

TEST(Bspline, EndConditionsNeedEnoughFunctions)
{
  // Degree 5 imposes u, u'' and u'''' at a fixed end, on its first five functions: ten in
  // all, which 5 elements have (n + p functions) and 4 do not.
  EXPECT_NO_THROW(SplineSpace(BsplineBasis(5, 4, 5, 1.0), true, true, true));
  EXPECT_THROW(SplineSpace(BsplineBasis(5, 4, 4, 1.0), true, true, true), InputError);
}
/// Every eigenvalue of the kind on `domain` at `n` elements, sorted.
template <int dim>
std::vector<double> sorted_eigenvalues(const Domain<dim>& domain,
                                       const unsigned int n,
                                       const std::map<std::string, std::string>& entries)
{
  std::vector<double> values;
  for (const auto& lambda :
       compute_all_eigenvalues(create_method<dim>("bspline", entries)->eigenproblem(domain, n)))
    values.push_back(lambda.real());
  std::sort(values.begin(), values.end());
  return values;
}

// Formulas section 8's tensor-sum identity: on a box the splines' eigenvalues are the sums of
// those of each edge, with the edge's end conditions and elements (n L_d / L_1 of them), for
// consistent mass, with and without outlier removal.
template <int dim>
void expect_tensor_sums(const std::array<double, dim>& lengths,
                        const std::vector<BoundaryCondition>& faces,
                        const unsigned int n,
                        const std::map<std::string, std::string>& entries)
{
  Domain<dim> box;
  box.edge_lengths = lengths;
  box.conditions = faces;
  std::vector<double> sums = {0.0};
  for (unsigned int d = 0; d < dim; ++d)
  {
    Domain<1> edge;
    edge.edge_lengths[0] = lengths[d];
    edge.conditions = {faces[2 * d], faces[2 * d + 1]};
    const unsigned int elements = std::lround(n * lengths[d] / lengths[0]);
    std::vector<double> next;
    for (const double sum : sums)
      for (const double lambda : sorted_eigenvalues<1>(edge, elements, entries))
        next.push_back(sum + lambda);
    sums = next;
  }
  std::sort(sums.begin(), sums.end());
  const std::vector<double> values = sorted_eigenvalues<dim>(box, n, entries);
  ASSERT_EQ(values.size(), sums.size());
  for (std::size_t k = 0; k < values.size(); ++k)
    EXPECT_NEAR(values[k], sums[k], 1e-10 * sums.back()) << dim << "D, eigenvalue " << k;
}

TEST(Bspline, BoxSpectraAreTheSumsOfTheEdgeSpectra)
{
  using C = BoundaryCondition;
  expect_tensor_sums<2>({{1.0, 0.6}}, {C::fixed, C::free, C::fixed, C::fixed}, 10,
                        {{"Degree", "3"}});
  expect_tensor_sums<2>({{1.0, 1.0}}, {C::fixed, C::fixed, C::free, C::fixed}, 8,
                        {{"Degree", "4"}, {"Outlier removal", "true"}});
  expect_tensor_sums<3>({{1.0, 0.5, 0.75}},
                        {C::fixed, C::fixed, C::free, C::fixed, C::fixed, C::free}, 6,
                        {{"Degree", "2"}});
}

// Lumped mass on a box changes the mass only: the stiffness stays Galerkin's, and the mass is
// the product of the edges' lumped masses, diagonal (the row sums of the tensor-product mass
// before the fixed faces' functions are eliminated). So the tensor-sum identity fails, as for
// FE_Q with Gauss stiffness and lumped mass (formulas section 8).
TEST(Bspline, BoxLumpedMassIsTheProductOfTheEdgesLumpedMasses)
{
  using C = BoundaryCondition;
  Domain<2> box;
  box.edge_lengths = {{1.0, 0.5}};
  box.conditions = {C::fixed, C::free, C::fixed, C::free};
  const std::map<std::string, std::string> lumped_entries{{"Degree", "3"},
                                                          {"Mass matrix", "lumped"}};
  const DiscreteProblem<2> consistent =
      create_method<2>("bspline", {{"Degree", "3"}})->eigenproblem(box, 6);
  const DiscreteProblem<2> lumped =
      create_method<2>("bspline", lumped_entries)->eigenproblem(box, 6);
  std::vector<DiscreteProblem<1>> edges;
  for (unsigned int d = 0; d < 2; ++d)
  {
    Domain<1> edge;
    edge.edge_lengths[0] = box.edge_lengths[d];
    edge.conditions = {box.conditions[2 * d], box.conditions[2 * d + 1]};
    edges.push_back(
        create_method<1>("bspline", lumped_entries)->eigenproblem(edge, d == 0 ? 6 : 3));
  }
  const unsigned int n = consistent.size(), nx = edges[0].size();
  ASSERT_EQ(lumped.size(), n);
  ASSERT_EQ(n, nx * edges[1].size());
  dealii::Vector<double> x(n), kx(n), kx_lumped(n);
  for (unsigned int i = 0; i < n; ++i)
  {
    x[i] = std::sin(1.0 + i);
    EXPECT_NEAR(lumped.B.el(i, i), edges[0].B.el(i % nx, i % nx) * edges[1].B.el(i / nx, i / nx),
                1e-15)
        << "row " << i;
    for (auto entry = lumped.B.begin(i); entry != lumped.B.end(i); ++entry)
    {
      if (entry->column() == i)
        continue;
      EXPECT_EQ(entry->value(), 0.0) << "row " << i;
    }
  }
  consistent.A.vmult(kx, x);
  lumped.A.vmult(kx_lumped, x);
  kx_lumped -= kx;
  EXPECT_LT(kx_lumped.linfty_norm(), 1e-12 * kx.linfty_norm());
}

// The interior symbol the dispersion study draws (formulas section 11): for quadratic splines
// Cottrell et al.'s closed form, for linear ones FE_Q(1)'s, lumped mass leaves K(theta) alone,
// and on a square (consistent mass) the symbol is the sum of the edges'.
TEST(Bspline, InteriorSymbolIsTheSmoothSplinesDispersionRelation)
{
  const auto symbol = [](const std::map<std::string, std::string>& entries,
                         const std::vector<dealii::Tensor<1, 1>>& k) {
    const auto method = create_method<1>("bspline", entries);
    return dynamic_cast<const InteriorSymbol<1>&>(*method).interior_symbol(k);
  };
  std::vector<dealii::Tensor<1, 1>> k(24);
  for (unsigned int j = 0; j < k.size(); ++j)
    k[j][0] = pi * (j + 1) / k.size();
  const auto quadratic = symbol({{"Degree", "2"}}, k), linear = symbol({{"Degree", "1"}}, k),
             lumped = symbol({{"Degree", "2"}, {"Mass matrix", "lumped"}}, k);
  for (unsigned int j = 0; j < k.size(); ++j)
  {
    const double c = std::cos(k[j][0]);
    EXPECT_NEAR(quadratic[j], 20.0 * (1.0 - c) * (2.0 + c) / (16.0 + 13.0 * c + c * c), 1e-13)
        << "theta = " << k[j][0];
    EXPECT_NEAR(linear[j], 6.0 * (1.0 - c) / (2.0 + c), 1e-13) << "theta = " << k[j][0];
    // Lumped, M(theta) = 1 and the quadratics' K(theta) = 2 (1 - cos theta)(2 + cos theta) / 3.
    EXPECT_NEAR(lumped[j], 2.0 * (1.0 - c) * (2.0 + c) / 3.0, 1e-13) << "theta = " << k[j][0];
  }
  const auto square = create_method<2>("bspline", {{"Degree", "3"}});
  const auto edge = create_method<1>("bspline", {{"Degree", "3"}});
  std::vector<dealii::Tensor<1, 2>> k2;
  std::vector<dealii::Tensor<1, 1>> kx, ky;
  for (const double a : {0.3, 1.1, 2.9})
    for (const double b : {0.7, 3.1})
    {
      k2.push_back(dealii::Tensor<1, 2>({a, b}));
      kx.push_back(dealii::Tensor<1, 1>({a}));
      ky.push_back(dealii::Tensor<1, 1>({b}));
    }
  const auto sum = dynamic_cast<const InteriorSymbol<2>&>(*square).interior_symbol(k2);
  const auto x = dynamic_cast<const InteriorSymbol<1>&>(*edge).interior_symbol(kx),
             y = dynamic_cast<const InteriorSymbol<1>&>(*edge).interior_symbol(ky);
  for (unsigned int j = 0; j < k2.size(); ++j)
    EXPECT_NEAR(sum[j], x[j] + y[j], 1e-13 * sum[j]) << j;
  // C^0 splines have p branches, as FE_Q(p).
  const auto c0 = create_method<1>("bspline", {{"Degree", "2"}, {"Continuity", "0"}});
  try
  {
    dynamic_cast<const InteriorSymbol<1>&>(*c0).interior_symbol(k);
    ADD_FAILURE() << "C^0 splines gave one symbol";
  }
  catch (const InputError& error)
  {
    EXPECT_NE(std::string(error.what()).find("2 branches"), std::string::npos) << error.what();
  }
}

TEST(Bspline, RefusesShapesOtherThanBoxes)
{
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  l_shape.conditions = {BoundaryCondition::fixed};
  EXPECT_THROW(create_method<2>("bspline")->check(l_shape), InputError);
  const Domain<2> square;
  EXPECT_NO_THROW(create_method<2>("bspline")->check(square));
}

StaticSolution<1> spline_static(const unsigned int p,
                                const unsigned int k,
                                const unsigned int n_elements,
                                const StaticProblem<1>& problem)
{
  const StaticSystem<1> system =
      spline_static_system(BsplineBasis(p, k, n_elements, 1.0), Domain<1>(), problem);
  return system.evaluate(solve_sparse_direct(system.system, system.rhs));
}

// The seed's problem, f = sin(pi x), u = sin(pi x) / pi^2, with a Dirichlet or a Neumann right
// end: L2 errors at rate p + 1 and H1 at rate p, smooth and C^0 splines alike, and the C^0
// splines' solution is FE_Q(p)'s (the same space), with the same L2 error to the round-off
// of the solution itself (max |u| = 0.1), not of the much smaller error.
TEST(Bspline, StaticErrorsConvergeAtRatesPPlusOneAndP)
{
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
  {
    StaticProblem<1> problem;
    if (right == BoundaryKind::neumann)
      problem.boundary[1] = {BoundaryKind::neumann, -1.0 / pi};
    for (unsigned int p = 1; p <= 4; ++p)
      for (const unsigned int k : {0u, p - 1})
      {
        const std::string where =
            "p = " + std::to_string(p) + ", C^" + std::to_string(k) + ", " + problem.case_name();
        const StaticSolution<1> coarse = spline_static(p, k, 8, problem),
                                fine = spline_static(p, k, 16, problem);
        EXPECT_NEAR(std::log2(coarse.error_l2 / fine.error_l2), p + 1.0, 0.1) << where;
        EXPECT_NEAR(std::log2(coarse.error_h1 / fine.error_h1), p, 0.1) << where;
      }
    for (unsigned int p = 2; p <= 4; ++p)
      EXPECT_NEAR(
          spline_static(p, 0, 16, problem).error_l2,
          testing::fem_static(Domain<1>(), fe_settings(p, MassMatrix::consistent, 16), problem)
              .error_l2,
          1e-14)
          << "p = " << p << ", " << problem.case_name();
  }
}
// The unknowns of a box are numbered with the first direction fastest, as the coordinates
// are: on a 1 x 0.6 box (no symmetry to hide a swap of x and y) the first mode's vector at
// the coordinates is sin(pi x) sin(pi y / 0.6), MAC above 0.999.
TEST(Bspline, BoxUnknownsSitWhereTheirCoordinatesSay)
{
  Domain<2> box;
  box.edge_lengths = {{1.0, 0.6}};
  const DiscreteProblem<2> problem =
      create_method<2>("bspline", {{"Degree", "3"}})->eigenproblem(box, 12);
  const Eigenpairs pairs = compute_eigenpairs(problem, true);
  double dot = 0.0, shape_norm = 0.0, vector_norm = 0.0;
  for (std::size_t i = 0; i < problem.coordinates.size(); ++i)
  {
    const dealii::Point<2>& x = problem.coordinates[i];
    const double shape = std::sin(pi * x[0]) * std::sin(pi * x[1] / 0.6);
    const double value = pairs.vectors[0][i].real();
    dot += shape * value;
    shape_norm += shape * shape;
    vector_norm += value * value;
  }
  EXPECT_GT(dot * dot / (shape_norm * vector_norm), 0.999);
}

// Lumped mass stays diagonal and positive with outlier removal, where an end combines several
// B-splines (p = 5: two combinations at each fixed end, p = 4: two at each free end).
TEST(Bspline, LumpedMassStaysDiagonalWithOutlierRemoval)
{
  for (const auto& [p, fixed] : std::vector<std::pair<unsigned int, bool>>{{5, true}, {4, false}})
  {
    const SplineSpace space(BsplineBasis(p, p - 1, 20, 1.0), fixed, fixed, true);
    const MatrixPair matrices = spline_matrices(space, true);
    EXPECT_TRUE(is_diagonal(matrices.B)) << "p = " << p;
    for (unsigned int r = 0; r < space.size; ++r)
      EXPECT_GT(matrices.B.diag_element(r), 0.0) << "p = " << p << ", function " << r;
  }
}
// The static problem on boxes: -lap u = f for the default u = sin(pi x) sin(pi y) (and sin(pi z))
// on a 1 x 0.5 (x 0.75) box, whose faces y = 0.5 and z = 0.75 carry nonzero Dirichlet data,
// and with the right and top faces Neumann: L2 errors at rate p + 1 and H1 at rate p. The
// edges are multiples of 1 / 4, so that every direction's elements double with n.
template <int dim>
void expect_box_static_rates(const unsigned int p,
                             const unsigned int coarse,
                             const double tolerance)
{
  Domain<dim> box;
  box.edge_lengths[0] = 1.0;
  box.edge_lengths[1] = 0.5;
  if constexpr (dim == 3)
    box.edge_lengths[2] = 0.75;
  const auto method = create_method<dim>("bspline", {{"Degree", std::to_string(p)}});
  for (const bool mixed : {false, true})
  {
    StaticProblem<dim> problem;
    if (mixed)
      problem.boundary[1].kind = problem.boundary[3].kind = BoundaryKind::neumann;
    std::vector<StaticSolution<dim>> solutions;
    for (const unsigned int n : {coarse, 2 * coarse})
    {
      const StaticSystem<dim> system = method->static_system(box, problem, n);
      solutions.push_back(system.evaluate(solve_sparse_direct(system.system, system.rhs)));
    }
    const std::string where =
        std::to_string(dim) + "D, p = " + std::to_string(p) + (mixed ? ", mixed" : ", dirichlet");
    EXPECT_NEAR(std::log2(solutions[0].error_l2 / solutions[1].error_l2), p + 1.0, tolerance)
        << where;
    EXPECT_NEAR(std::log2(solutions[0].error_h1 / solutions[1].error_h1), p, tolerance) << where;
  }
}

TEST(Bspline, BoxStaticErrorsConvergeAtRatesPPlusOneAndP)
{
  expect_box_static_rates<2>(2, 16, 0.1);
  expect_box_static_rates<2>(3, 16, 0.1);
  // Three dimensions on coarse meshes, still approaching the asymptotic rates.
  expect_box_static_rates<3>(2, 8, 0.15);
}
// The L2-projected derivatives on a 1 x 0.5 box of f = sin(pi x) sin(pi y): the gradient
// converges at rate p at the element corners, the Laplacian at p - 1, as FE_Q's do.
TEST(Bspline, BoxDerivativesConvergeAtRatesPAndPMinusOne)
{
  Domain<2> box;
  box.edge_lengths = {{1.0, 0.5}};
  const dealii::FunctionParser<2> f("sin(pi*x)*sin(pi*y)", "pi=" + std::to_string(pi));
  const auto errors = [&](const unsigned int p, const unsigned int n) {
    const DerivativeSample<2> sample =
        create_method<2>("bspline", {{"Degree", std::to_string(p)}})->derivatives(box, f, n);
    double gradient = 0.0, laplacian = 0.0;
    for (std::size_t i = 0; i < sample.coordinates.size(); ++i)
    {
      const double x = sample.coordinates[i][0], y = sample.coordinates[i][1];
      gradient = std::max(
          {gradient, std::abs(sample.gradient[i][0] - pi * std::cos(pi * x) * std::sin(pi * y)),
           std::abs(sample.gradient[i][1] - pi * std::sin(pi * x) * std::cos(pi * y))});
      laplacian = std::max(laplacian, std::abs(sample.laplacian[i] +
                                               2 * pi * pi * std::sin(pi * x) * std::sin(pi * y)));
    }
    return std::make_pair(gradient, laplacian);
  };
  for (const unsigned int p : {2u, 3u})
  {
    const auto coarse = errors(p, 16), fine = errors(p, 32);
    EXPECT_GT(std::log2(coarse.first / fine.first), p - 0.1) << "p = " << p;
    EXPECT_NEAR(std::log2(coarse.second / fine.second), p - 1.0, 0.1) << "p = " << p;
  }
}
// The VTU fields of the kind are the splines' values at the element corners: the first mode
// of the fixed square, whose coefficients only approximate its values, is sin(pi x) sin(pi y)
// there to the discretisation error, zero on the boundary, and a free bar's constant field
// (every coefficient one) is one at every corner.
TEST(Bspline, FieldOutputIsTheSplineAtTheCorners)
{
  const SplineSpace free_bar(BsplineBasis(3, 2, 6, 1.0), false, false, false);
  for (const double value :
       spline_values_at_corners<1>({free_bar}, std::vector<double>(free_bar.size, 1.0)))
    EXPECT_NEAR(value, 1.0, 1e-14);

  const unsigned int n = 16;
  const SplineSpace edge(BsplineBasis(3, 2, n, 1.0), true, true, false);
  Domain<2> square;
  const DiscreteProblem<2> problem =
      create_method<2>("bspline", {{"Degree", "3"}})->eigenproblem(square, n);
  const Eigenpairs pairs = compute_eigenpairs(problem, true);
  std::vector<double> mode;
  for (const auto& component : pairs.vectors[0])
    mode.push_back(component.real());
  const std::vector<dealii::Point<2>> corners = element_corners<2>({edge.basis, edge.basis});
  const std::vector<double> values = spline_values_at_corners<2>({edge, edge}, mode);
  // The mode's sign and scale: fitted at the centre.
  const double scale = values[(n + 1) * (n / 2) + n / 2];
  for (std::size_t k = 0; k < corners.size(); ++k)
    EXPECT_NEAR(values[k] / scale, std::sin(pi * corners[k][0]) * std::sin(pi * corners[k][1]),
                1e-5)
        << corners[k];
  ASSERT_NE(problem.field_output, nullptr);
  const std::vector<ResultFile> files = problem.field_output->vtu("mode", {{"u", mode}});
  ASSERT_EQ(files.size(), 1u);
  EXPECT_NE(files[0].content.find("NumberOfPoints=\"" + std::to_string(corners.size()) + "\""),
            std::string::npos);
}
// In the matched ordering the outliers' modes resemble no exact mode: on the fixed square
// (p = 3, 12 elements per edge) every mode named spurious lies above 1.05 of its exact
// frequency, and outlier removal leaves none.
TEST(Bspline, MatchedOrderingNamesTheOutliersModesSpurious)
{
  const Domain<2> square;
  for (const bool removal : {false, true})
  {
    const DiscreteProblem<2> problem =
        create_method<2>("bspline",
                         {{"Degree", "3"}, {"Outlier removal", removal ? "true" : "false"}})
            ->eigenproblem(square, removal ? 14 : 12);
    Eigenpairs pairs = compute_eigenpairs(problem, true);
    const FrequencyRatioSpectrum spectrum = matched_frequency_ratio_spectrum(
        square.exact_spectrum(), problem.coordinates, problem.components, pairs, ModeMatching());
    unsigned int spurious = 0;
    for (const auto& mode : spectrum.modes)
      if (mode.spurious)
      {
        ++spurious;
        EXPECT_GT(mode.omega_ratio, 1.05) << "mode " << mode.n;
      }
    if (removal)
      EXPECT_EQ(spurious, 0u);
    else
      EXPECT_GT(spurious, 0u);
  }
}
} // namespace
} // namespace sphfem

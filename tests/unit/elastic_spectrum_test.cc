#include "spectrum_helpers.h"

#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/full_matrix.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
namespace
{
using BC = BoundaryCondition;
const double pi = dealii::numbers::PI;

template <int dim>
Domain<dim> elastic_box(const std::vector<double>& lengths,
                        const std::vector<BC>& faces,
                        const double nu = 0.3,
                        const PlaneState plane = PlaneState::strain)
{
  Domain<dim> domain;
  std::copy(lengths.begin(), lengths.end(), domain.edge_lengths.begin());
  domain.conditions = faces;
  domain.equation = make_elasticity<dim>(1.0, nu, plane);
  return domain;
}

TEST(ElasticExactSpectrum, RollerSquareHasOnePAndOneSModePerWaveVector)
{
  // Formulas section 12: E = 1, nu = 0.3, rho = 1, plane strain; omega^2 = c_S^2 |k|^2 (S) and
  // c_P^2 |k|^2 (P), k = (m, n) pi; one index 0 leaves only the P mode.
  const Domain<2> square =
      elastic_box<2>({1.0, 1.0}, {BC::roller, BC::roller, BC::roller, BC::roller});
  const double mu = 1.0 / 2.6, lambda = 0.3 / (1.3 * 0.4);
  const double c_s2 = mu, c_p2 = lambda + 2 * mu;
  EXPECT_NEAR(square.wave_speed(), std::sqrt(c_s2), 1e-15);
  const ExactSpectrum<2>& exact = square.exact_spectrum();
  EXPECT_EQ(exact.n_rigid_modes(), 0u);
  EXPECT_TRUE(exact.has_branches());
  // omega^2 = c_S^2 lambda: 7.592003 S(1,1), 13.286006 P(0,1), P(1,0), 18.980008 S(1,2),
  // S(2,1), 26.572012 P(1,1), 30.368014 S(2,2) (an independent computation).
  const std::vector<std::pair<double, std::vector<std::string>>> expected = {
      {7.592003, {"S"}},
      {13.286006, {"P", "P"}},
      {18.980008, {"S", "S"}},
      {26.572012, {"P"}},
      {30.368014, {"S"}}};
  const auto clusters = exact.lowest(7);
  ASSERT_GE(clusters.size(), expected.size());
  for (std::size_t c = 0; c < expected.size(); ++c)
  {
    const double omega2 = c_s2 * clusters[c].wavenumber * clusters[c].wavenumber;
    EXPECT_NEAR(omega2, expected[c].first, 1e-6) << "cluster " << c;
    EXPECT_EQ(exact.branches(clusters[c]), expected[c].second) << "cluster " << c;
  }
  // The closed forms themselves.
  EXPECT_NEAR(c_s2 * std::pow(clusters[0].wavenumber, 2), c_s2 * 2 * pi * pi, 1e-12);
  EXPECT_NEAR(c_s2 * std::pow(clusters[3].wavenumber, 2), c_p2 * 2 * pi * pi, 1e-12);
}

/// d/dx_j of component `a` of the cluster's shape `column` at x (fourth-order differences).
template <int dim>
double shape_derivative(const ExactSpectrum<dim>& exact,
                        const ExactCluster& cluster,
                        const unsigned int column,
                        const dealii::Point<dim>& x,
                        const unsigned int a,
                        const unsigned int j,
                        const double h)
{
  const auto at = [&](const double offset) {
    return exact.shapes(cluster, {x + offset * dealii::Point<dim>::unit_vector(j)}, {a})(0, column);
  };
  return (8 * (at(h) - at(-h)) - (at(2 * h) - at(-2 * h))) / (12 * h);
}

/// The largest |u| of column `column` of the cluster's shapes over a grid inside the box.
template <int dim>
double shape_size(const Domain<dim>& domain, const ExactCluster& cluster, const unsigned int column)
{
  double size = 0.0;
  for (unsigned int index = 0; index < dealii::Utilities::fixed_power<dim>(5u); ++index)
  {
    dealii::Point<dim> x;
    for (unsigned int e = 0, rest = index; e < dim; ++e, rest /= 5)
      x[e] = domain.edge_lengths[e] * (0.05 + 0.9 * (rest % 5) / 4.0);
    for (unsigned int a = 0; a < dim; ++a)
      size = std::max(size, std::abs(domain.exact_spectrum().shapes(cluster, {x}, {a})(0, column)));
  }
  return size;
}

/// The largest residual of c_S^2 k^2 u + div sigma(u) / rho over the cluster's shapes at
/// `points`, relative to c_S^2 k^2 max |u| (second derivatives by nested differences).
template <int dim>
double navier_residual(const Domain<dim>& domain,
                       const ExactCluster& cluster,
                       const std::vector<dealii::Point<dim>>& points)
{
  const ExactSpectrum<dim>& exact = domain.exact_spectrum();
  const Equation<dim>& equation = *domain.equation;
  const double h = 1e-3;
  double worst = 0.0;
  for (unsigned int column = 0; column < cluster.multiplicity; ++column)
  {
    const double size = shape_size(domain, cluster, column);
    for (const auto& x : points)
      for (unsigned int a = 0; a < dim; ++a)
      {
        // div sigma over mu: sum_jbl C(a, j, b, l) d_j d_l u_b.
        double divergence = 0.0;
        for (unsigned int j = 0; j < dim; ++j)
          for (unsigned int b = 0; b < dim; ++b)
            for (unsigned int l = 0; l < dim; ++l)
            {
              const double c = equation.stiffness_coefficient(a, j, b, l);
              if (c == 0.0)
                continue;
              const auto d_l = [&](const double offset) {
                return shape_derivative(exact, cluster, column,
                                        x + offset * dealii::Point<dim>::unit_vector(j), b, l, h);
              };
              divergence += c * (8 * (d_l(h) - d_l(-h)) - (d_l(2 * h) - d_l(-2 * h))) / (12 * h);
            }
        const double k2 = cluster.wavenumber * cluster.wavenumber;
        const double residual = k2 * exact.shapes(cluster, {x}, {a})(0, column) + divergence;
        worst = std::max(worst, std::abs(residual) / (k2 * size));
      }
  }
  return worst;
}

/// The largest traction sigma . n over mu (all components for a free face; the tangential
/// ones for a roller, whose normal displacement is checked too) on the face x_d = value,
/// relative to k max |u|.
template <int dim>
double face_residual(const Domain<dim>& domain,
                     const ExactCluster& cluster,
                     const unsigned int d,
                     const double value,
                     const bool roller)
{
  const ExactSpectrum<dim>& exact = domain.exact_spectrum();
  const Equation<dim>& equation = *domain.equation;
  const double h = 1e-4;
  double worst = 0.0;
  for (unsigned int column = 0; column < cluster.multiplicity; ++column)
  {
    const double gradient_size = cluster.wavenumber * shape_size(domain, cluster, column);
    for (const double s : {0.13, 0.41, 0.77})
      for (const double t : {0.29, 0.63})
      {
        dealii::Point<dim> x;
        for (unsigned int e = 0, k = 0; e < dim; ++e)
          if (e != d)
            x[e] = domain.edge_lengths[e] * (k++ == 0 ? s : t);
        x[d] = value;
        std::array<std::array<double, dim>, dim> gradient;
        for (unsigned int b = 0; b < dim; ++b)
          for (unsigned int l = 0; l < dim; ++l)
          {
            // One-sided into the body at the face itself.
            const double sign = value > 0.0 ? -1.0 : 1.0;
            const auto at = [&](const double offset) {
              return exact.shapes(cluster, {x + sign * offset * dealii::Point<dim>::unit_vector(l)},
                                  {b})(0, column);
            };
            gradient[b][l] = l == d ? sign *
                                          (-25 * at(0) + 48 * at(h) - 36 * at(2 * h) +
                                           16 * at(3 * h) - 3 * at(4 * h)) /
                                          (12 * h)
                                    : shape_derivative(exact, cluster, column, x, b, l, h);
          }
        for (unsigned int a = 0; a < dim; ++a)
        {
          if (roller && a == d)
          {
            worst = std::max(worst, std::abs(exact.shapes(cluster, {x}, {a})(0, column)) *
                                        cluster.wavenumber / gradient_size);
            continue;
          }
          double traction = 0.0;
          for (unsigned int b = 0; b < dim; ++b)
            for (unsigned int l = 0; l < dim; ++l)
              traction += equation.stiffness_coefficient(a, d, b, l) * gradient[b][l];
          worst = std::max(worst, std::abs(traction) / gradient_size);
        }
      }
  }
  return worst;
}

TEST(ElasticExactSpectrum, BoxShapesSolveNavierAndHoldTheirFaces)
{
  const Domain<2> square =
      elastic_box<2>({1.0, 1.5}, {BC::roller, BC::roller, BC::roller, BC::roller});
  const Domain<2> periodic =
      elastic_box<2>({1.0, 1.5}, {BC::periodic, BC::periodic, BC::roller, BC::roller});
  const Domain<3> cube = elastic_box<3>({1.0, 1.2, 0.8}, {BC::roller, BC::roller, BC::periodic,
                                                          BC::periodic, BC::roller, BC::roller});
  const std::vector<dealii::Point<2>> points2 = {{0.31, 0.47}, {0.73, 1.12}};
  const std::vector<dealii::Point<3>> points3 = {{0.31, 0.47, 0.2}, {0.73, 0.9, 0.61}};
  for (const auto& cluster : square.exact_spectrum().lowest(30))
  {
    EXPECT_LT(navier_residual(square, cluster, points2), 1e-6) << cluster.wavenumber;
    for (unsigned int d = 0; d < 2; ++d)
      for (const double value : {0.0, square.edge_lengths[d]})
        EXPECT_LT(face_residual(square, cluster, d, value, true), 1e-7);
  }
  for (const auto& cluster : periodic.exact_spectrum().lowest(30))
  {
    EXPECT_LT(navier_residual(periodic, cluster, points2), 1e-6) << cluster.wavenumber;
    for (const double value : {0.0, periodic.edge_lengths[1]})
      EXPECT_LT(face_residual(periodic, cluster, 1, value, true), 1e-7);
    // Periodic: the same at x = 0 and x = L.
    for (unsigned int a = 0; a < 2; ++a)
      EXPECT_LT((periodic.exact_spectrum().shapes(cluster, {{0.0, 0.37}}, {a}) -
                 periodic.exact_spectrum().shapes(cluster, {{1.0, 0.37}}, {a}))
                    .norm(),
                1e-12);
  }
  for (const auto& cluster : cube.exact_spectrum().lowest(40))
  {
    EXPECT_LT(navier_residual(cube, cluster, points3), 1e-6) << cluster.wavenumber;
    for (const unsigned int d : {0u, 2u})
      for (const double value : {0.0, cube.edge_lengths[d]})
        EXPECT_LT(face_residual(cube, cluster, d, value, true), 1e-7);
  }
}

TEST(ElasticExactSpectrum, CountsOnePAndRMinusOneSModesPerIndexTripleIn3D)
{
  // Per (l, m, n) with r nonzero indices one P and r - 1 S modes (formulas section 12).
  const Domain<3> cube = elastic_box<3>({1.0, 1.0, 1.0}, std::vector<BC>(6, BC::roller));
  const double ratio2 =
      std::pow(static_cast<const ElasticityEquation<3>&>(*cube.equation).speed_ratio(), 2);
  // Lowest S: |k|^2 = 2 pi^2 (three of (1,1,0) with one S each); lowest P: pi^2 r^2 (three).
  const auto clusters = cube.exact_spectrum().lowest(12);
  std::map<std::pair<long long, std::string>, unsigned int> count;
  for (const auto& cluster : clusters)
    for (const auto& branch : cube.exact_spectrum().branches(cluster))
      ++count[{std::llround(1e6 * cluster.wavenumber * cluster.wavenumber / (pi * pi)), branch}];
  EXPECT_EQ((count[{2000000, "S"}]), 3u);                    // (1,1,0) and permutations
  EXPECT_EQ((count[{std::llround(1e6 * ratio2), "P"}]), 3u); // (1,0,0) ...
  EXPECT_EQ((count[{3000000, "S"}]), 2u);                    // (1,1,1): r - 1 = 2
}

TEST(ElasticExactSpectrum, RigidModesFollowTheBoundaryParts)
{
  using D2 = std::vector<BC>;
  const auto count2 = [](const D2& faces) {
    return elastic_box<2>({1.0, 1.0}, faces).n_rigid_modes();
  };
  EXPECT_EQ(count2(D2(4, BC::free)), 3u); // two translations and a rotation
  EXPECT_EQ(count2(D2(4, BC::roller)), 0u);
  EXPECT_EQ(count2({BC::fixed, BC::free, BC::free, BC::free}), 0u);
  EXPECT_EQ(count2({BC::roller, BC::free, BC::free, BC::free}), 1u); // sliding along the face
  EXPECT_EQ(count2({BC::roller, BC::free, BC::roller, BC::free}), 0u);
  EXPECT_EQ(count2({BC::periodic, BC::periodic, BC::free, BC::free}), 2u); // translations only
  EXPECT_EQ(count2({BC::periodic, BC::periodic, BC::roller, BC::roller}), 1u);
  EXPECT_EQ(elastic_box<3>({1.0, 1.0, 1.0}, std::vector<BC>(6, BC::free)).n_rigid_modes(), 6u);
  EXPECT_EQ(elastic_box<3>({1.0, 1.0, 1.0},
                           {BC::roller, BC::free, BC::free, BC::free, BC::free, BC::free})
                .n_rigid_modes(),
            3u); // two translations in the face's plane, the rotation about its normal
  Domain<3> ball;
  ball.shape = Shape::ball;
  ball.conditions = {BC::roller};
  ball.equation = make_elasticity<3>(1.0, 0.3);
  EXPECT_EQ(ball.n_rigid_modes(), 3u); // a roller sphere turns freely
  ball.conditions = {BC::free};
  EXPECT_EQ(ball.n_rigid_modes(), 6u);
}

TEST(ElasticFiniteElements, FreeBodiesHaveTheirRigidModesAtZero)
{
  const auto zeros = [](const auto& domain, const unsigned int n) {
    const auto values =
        testing::sorted_fe_eigenvalues(domain, testing::fe_settings(1, MassMatrix::consistent, n));
    unsigned int count = 0;
    for (const double value : values)
      count += std::abs(value) < 1e-9 * values.back();
    return count;
  };
  EXPECT_EQ(zeros(elastic_box<2>({1.0, 1.0}, std::vector<BC>(4, BC::free)), 4), 3u);
  EXPECT_EQ(zeros(elastic_box<3>({1.0, 1.0, 1.0}, std::vector<BC>(6, BC::free)), 2), 6u);
  EXPECT_EQ(zeros(elastic_box<2>({1.0, 1.0}, {BC::periodic, BC::periodic, BC::free, BC::free}), 4),
            2u);
  EXPECT_EQ(zeros(elastic_box<2>({1.0, 1.0}, {BC::roller, BC::free, BC::free, BC::free}), 4), 1u);
  // A disc on a roller still turns about its centre: the rotation (-y, x) is tangent at every
  // boundary node, so the curved normal constraints keep it. Free, it has all three.
  Domain<2> disc = elastic_box<2>({1.0, 1.0}, {BC::roller});
  disc.shape = Shape::ball;
  EXPECT_EQ(disc.n_rigid_modes(), 1u);
  EXPECT_EQ(zeros(disc, 2), 1u);
  disc.conditions = {BC::free};
  EXPECT_EQ(zeros(disc, 2), 3u);
}

TEST(ElasticFiniteElements, RollerSquareConvergesAtTwiceTheDegreeOnBothBranches)
{
  // The matched modes of FESystem(FE_Q(p), 2) against the P and S closed forms.
  const Domain<2> square = elastic_box<2>({1.0, 1.0}, std::vector<BC>(4, BC::roller));
  for (unsigned int p = 1; p <= 3; ++p)
  {
    const auto ratios = [&](const unsigned int n) {
      const DiscreteProblem<2> problem =
          FiniteElementModel<2>(square, testing::fe_settings(p, MassMatrix::consistent, n))
              .eigenproblem();
      Eigenpairs pairs = compute_eigenpairs(problem, true);
      const auto spectrum = matched_frequency_ratio_spectrum(
          square.exact_spectrum(), problem.coordinates, problem.components, pairs, ModeMatching());
      // The first S mode (1, 1) and the first P mode (0, 1) / (1, 0).
      std::map<std::string, double> first;
      for (const auto& mode : spectrum.modes)
        if (!mode.spurious && first.count(mode.branch) == 0)
          first[mode.branch] = mode.omega_ratio;
      return first;
    };
    const unsigned int n0 = p == 1 ? 8 : 4;
    auto coarse = ratios(n0), fine = ratios(2 * n0);
    for (const std::string branch : {"S", "P"})
    {
      ASSERT_EQ(coarse.count(branch), 1u) << branch;
      EXPECT_GT(coarse[branch], 1.0) << "consistent mass lies above";
      const double rate = testing::observed_rate(coarse[branch] - 1.0, fine[branch] - 1.0, 1, 2);
      EXPECT_NEAR(rate, 2.0 * p, 0.15) << "p = " << p << ", branch " << branch;
    }
  }
}
} // namespace
} // namespace sphfem

namespace sphfem
{
namespace
{
Domain<2> lamb_strip(const double length, const double thickness, const double nu = 0.3)
{
  return elastic_box<2>({length, thickness}, {BC::periodic, BC::periodic, BC::free, BC::free}, nu);
}

/// c_R / c_S from Rayleigh's equation (2 - xi^2)^2 = 4 sqrt(1 - xi^2) sqrt(1 - xi^2 / r^2),
/// r = c_P / c_S, by bisection on (0, 1).
double rayleigh_speed_ratio(const double r)
{
  const auto f = [&](const double xi) {
    return std::pow(2.0 - xi * xi, 2) -
           4.0 * std::sqrt(1.0 - xi * xi) * std::sqrt(1.0 - xi * xi / (r * r));
  };
  double low = 0.5, high = 0.999999;
  for (int i = 0; i < 200; ++i)
  {
    const double middle = 0.5 * (low + high);
    ((f(middle) > 0.0) == (f(low) > 0.0) ? low : high) = middle;
  }
  return 0.5 * (low + high);
}

TEST(RayleighLambStrip, ShapesSolveNavierWithFreeFaces)
{
  const Domain<2> strip = lamb_strip(2.0, 0.5);
  const ExactSpectrum<2>& exact = strip.exact_spectrum();
  EXPECT_EQ(exact.n_rigid_modes(), 2u);
  const std::vector<dealii::Point<2>> points = {{0.31, 0.11}, {1.37, 0.29}, {0.9, 0.46}};
  unsigned int symmetric = 0, antisymmetric = 0;
  for (const auto& cluster : exact.lowest(40))
  {
    EXPECT_LT(navier_residual(strip, cluster, points), 1e-6) << cluster.wavenumber;
    for (const double value : {0.0, strip.edge_lengths[1]})
      EXPECT_LT(face_residual(strip, cluster, 1, value, false), 1e-7) << cluster.wavenumber;
    for (const auto& branch : exact.branches(cluster))
    {
      symmetric += branch[0] == 'S';
      antisymmetric += branch[0] == 'A';
    }
  }
  EXPECT_GT(symmetric, 10u);
  EXPECT_GT(antisymmetric, 10u);
}

TEST(RayleighLambStrip, ThicknessModesAtZeroWavenumberAndRayleighWavesAtShortOnes)
{
  const double nu = 0.25;
  // A strip many wavelengths thick: its lowest S0 and A0 roots at k travel at c_R.
  const Domain<2> thick = lamb_strip(1.0, 6.0, nu);
  const double r = static_cast<const ElasticityEquation<2>&>(*thick.equation).speed_ratio();
  const double c_r = rayleigh_speed_ratio(r);
  EXPECT_NEAR(c_r, 0.9194, 1e-4); // nu = 1/4: c_R = 0.9194 c_S
  const double k = 2.0 * pi * 3;  // the wave vector of x index 3, kH = 113
  const auto clusters = thick.exact_spectrum().between(0.0, 1.01 * c_r * k);
  std::map<std::string, double> lowest;
  for (const auto& cluster : clusters)
    for (const auto& branch : thick.exact_spectrum().branches(cluster))
      if ((branch == "S0" || branch == "A0") && cluster.wavenumber > 0.9 * c_r * k)
        lowest[branch] = cluster.wavenumber;
  ASSERT_EQ(lowest.size(), 2u);
  EXPECT_NEAR(lowest["S0"] / k, c_r, 1e-12);
  EXPECT_NEAR(lowest["A0"] / k, c_r, 1e-12);

  // k = 0: omega = n pi c_S / H and n pi c_P / H.
  const Domain<2> strip = lamb_strip(2.0, 0.5, nu);
  std::vector<double> thickness_modes;
  for (unsigned int n = 1; n <= 4; ++n)
    for (const double c : {1.0, r})
      thickness_modes.push_back(c * n * pi / 0.5);
  for (const double kappa : thickness_modes)
  {
    const auto near = strip.exact_spectrum().between(kappa * (1 - 1e-14), kappa * (1 + 1e-14));
    EXPECT_EQ(near.size(), 1u) << kappa;
  }
}

TEST(RayleighLambStrip, RootsMatchConvergedFiniteElements)
{
  // FESystem(FE_Q(4), 2) on the periodic strip converges to the roots at rate 2p = 8 over the
  // first 20 frequencies, the free faces' modes included: the root finder is what the
  // elements converge to.
  const Domain<2> strip = lamb_strip(1.0, 0.5);
  const unsigned int p = 4;
  const auto ratios = [&](const unsigned int n) {
    const DiscreteProblem<2> problem =
        FiniteElementModel<2>(strip, testing::fe_settings(p, MassMatrix::consistent, n))
            .eigenproblem();
    EXPECT_EQ(problem.size(), 2 * (p * n) * (p * n / 2 + 1)) << "the periodic pair is merged";
    Eigenpairs pairs = compute_eigenpairs(problem, true);
    const auto spectrum = matched_frequency_ratio_spectrum(
        strip.exact_spectrum(), problem.coordinates, problem.components, pairs, ModeMatching());
    EXPECT_EQ(spectrum.rigid_mode_lambdas.size(), 2u);
    std::vector<double> errors;
    for (const auto& mode : spectrum.modes)
      if (!mode.spurious && mode.n <= 20)
        errors.push_back(mode.omega_ratio - 1.0);
    return errors;
  };
  const auto coarse = ratios(4), fine = ratios(8);
  ASSERT_GE(coarse.size(), 20u);
  ASSERT_GE(fine.size(), 20u);
  std::vector<double> rates;
  for (std::size_t m = 0; m < 20; ++m)
  {
    EXPECT_GT(fine[m], 0.0) << "consistent mass lies above, mode " << m + 1;
    EXPECT_LT(fine[m], 3e-5) << "mode " << m + 1;
    rates.push_back(testing::observed_rate(coarse[m], fine[m], 1, 2));
    EXPECT_GT(rates.back(), 6.0) << "mode " << m + 1;
  }
  std::sort(rates.begin(), rates.end());
  EXPECT_NEAR(rates[rates.size() / 2], 2.0 * p, 0.3) << "the median rate";
}
} // namespace
} // namespace sphfem

namespace sphfem
{
namespace
{
/// omega_h / omega - 1 of the first matched mode of each branch, from the 30 lowest modes.
template <int dim>
std::map<std::string, double> first_errors_by_branch(const Domain<dim>& domain,
                                                     const FiniteElementSettings& s)
{
  const DiscreteProblem<dim> problem = FiniteElementModel<dim>(domain, s).eigenproblem();
  const double k1 = domain.exact_spectrum().wavenumber(1);
  Eigenpairs pairs = arpack_eigenpairs(problem, 30, -0.5 * k1 * k1);
  const auto spectrum =
      matched_frequency_ratio_spectrum(domain.exact_spectrum(), problem.coordinates,
                                       problem.components, pairs, ModeMatching(), problem.size());
  std::map<std::string, double> first;
  for (const auto& mode : spectrum.modes)
    if (!mode.spurious && first.count(mode.branch) == 0)
      first[mode.branch] = mode.omega_ratio - 1.0;
  return first;
}

TEST(ElasticFiniteElements, RollerCubeConvergesAtTwiceTheDegreeOnBothBranches)
{
  const Domain<3> cube = elastic_box<3>({1.0, 1.0, 1.0}, std::vector<BC>(6, BC::roller));
  for (unsigned int p = 1; p <= 2; ++p)
  {
    const unsigned int n0 = p == 1 ? 4 : 2;
    auto coarse = first_errors_by_branch(cube, testing::fe_settings(p, MassMatrix::consistent, n0));
    auto fine =
        first_errors_by_branch(cube, testing::fe_settings(p, MassMatrix::consistent, 2 * n0));
    for (const std::string branch : {"S", "P"})
    {
      ASSERT_EQ(fine.count(branch), 1u) << branch;
      EXPECT_NEAR(testing::observed_rate(coarse[branch], fine[branch], 1, 2), 2.0 * p, 0.2)
          << "p = " << p << ", branch " << branch;
    }
  }
}

TEST(PeriodicBoxes, ScalarAndElasticSpectraAreThePureInteriorOnes)
{
  // Scalar: k = 2 pi (m, n), each +-k pair a cos and a sin mode, the constant rigid.
  Domain<2> scalar;
  scalar.conditions.assign(4, BC::periodic);
  const ExactSpectrum<2>& exact = scalar.exact_spectrum();
  EXPECT_EQ(exact.n_rigid_modes(), 1u);
  const auto clusters = exact.lowest(12);
  EXPECT_NEAR(clusters[0].wavenumber, 2 * pi, 1e-14);
  EXPECT_EQ(clusters[0].multiplicity, 4u); // (+-1, 0) and (0, +-1)
  EXPECT_NEAR(clusters[1].wavenumber, 2 * pi * std::sqrt(2.0), 1e-14);
  EXPECT_EQ(clusters[1].multiplicity, 4u); // (1, 1) and (1, -1), each cos and sin

  // The discrete problem has one unknown per node of the torus. FE_Q(1)'s lowest eigenvalue
  // is the 1D symbol at theta = 2 pi h (formulas section 6), with multiplicity four; FE_Q(2)
  // converges to 4 pi^2 at rate 2p.
  for (unsigned int p = 1; p <= 2; ++p)
  {
    const auto lowest = [&](const unsigned int n) {
      const auto values = testing::sorted_fe_eigenvalues(
          scalar, testing::fe_settings(p, MassMatrix::consistent, n));
      EXPECT_EQ(values.size(), (p * n) * (p * n));
      EXPECT_LT(std::abs(values[0]), 1e-10) << "the constant";
      EXPECT_NEAR(values[4], values[1], 1e-10 * values[1]) << "(+-1, 0), (0, +-1)";
      return values[1];
    };
    if (p == 1)
    {
      const unsigned int n = 8;
      const double theta = 2 * pi / n;
      EXPECT_NEAR(lowest(n), 6.0 * n * n * (1 - std::cos(theta)) / (2 + std::cos(theta)),
                  1e-11 * 4 * pi * pi);
      continue;
    }
    const auto error = [&](const unsigned int n) { return std::sqrt(lowest(n)) / (2 * pi) - 1.0; };
    EXPECT_NEAR(testing::observed_rate(error(8), error(16), 1, 2), 2.0 * p, 0.1);
  }

  // Elastic: per k one P and one S mode, two translations; matched by shape at rate 2p.
  const Domain<2> torus = elastic_box<2>({1.0, 1.0}, std::vector<BC>(4, BC::periodic));
  EXPECT_EQ(torus.n_rigid_modes(), 2u);
  const auto elastic = torus.exact_spectrum().lowest(8);
  EXPECT_EQ(torus.exact_spectrum().branches(elastic[0]), std::vector<std::string>(4, "S"));
  const auto coarse =
      first_errors_by_branch(torus, testing::fe_settings(2, MassMatrix::consistent, 4));
  const auto fine =
      first_errors_by_branch(torus, testing::fe_settings(2, MassMatrix::consistent, 8));
  for (const std::string branch : {"S", "P"})
    EXPECT_NEAR(testing::observed_rate(coarse.at(branch), fine.at(branch), 1, 2), 4.0, 0.2)
        << branch;
}

TEST(ElasticFiniteElements, BilinearRollerBoxSeparatesIntoTwoByTwoBlocks)
{
  // The tensor-sum identity does not hold for elasticity (its K couples the components), but
  // on a uniform roller box FESystem(FE_Q(1), 2), with any of the three mass matrices (and
  // Gauss-Lobatto stiffness for spectral elements), keeps each pair of sampled waves
  // (sin(m pi x) cos(n pi y), 0) and (0, cos(m pi x) sin(n pi y)) invariant: K and M map their
  // span into itself, so the spectrum is the union of 2 x 2 eigenproblems, one per (m, n).
  const Domain<2> box = elastic_box<2>({1.0, 1.5}, std::vector<BC>(4, BC::roller));
  const unsigned int n = 4; // cells along x; 6 along y
  for (const MassMatrix mass :
       {MassMatrix::consistent, MassMatrix::lumped, MassMatrix::spectral_element})
  {
    const DiscreteProblem<2> problem =
        FiniteElementModel<2>(box, testing::fe_settings(1, mass, n)).eigenproblem();
    const unsigned int size = problem.size();
    std::vector<double> block_values;
    for (unsigned int m = 0; m <= n; ++m)
      for (unsigned int l = 0; l <= 6; ++l)
      {
        // The two sampled waves (either may vanish at every node).
        std::vector<dealii::Vector<double>> waves;
        for (unsigned int c = 0; c < 2; ++c)
        {
          dealii::Vector<double> wave(size);
          for (unsigned int i = 0; i < size; ++i)
          {
            const auto& x = problem.coordinates[i];
            const double kx = m * pi, ky = l * pi / 1.5;
            if (problem.component(i) == c)
              wave[i] = c == 0 ? std::sin(kx * x[0]) * std::cos(ky * x[1])
                               : std::cos(kx * x[0]) * std::sin(ky * x[1]);
          }
          if (wave.l2_norm() > 1e-8)
            waves.push_back(wave);
        }
        if (waves.empty())
          continue;
        // K W = M W X: X = (W^T M W)^-1 W^T K W, and the residual vanishes.
        const unsigned int r = waves.size();
        dealii::FullMatrix<double> wkw(r), wmw(r);
        std::vector<dealii::Vector<double>> kw(r, dealii::Vector<double>(size)),
            mw(r, dealii::Vector<double>(size));
        for (unsigned int a = 0; a < r; ++a)
        {
          problem.A.vmult(kw[a], waves[a]);
          problem.B.vmult(mw[a], waves[a]);
        }
        for (unsigned int a = 0; a < r; ++a)
          for (unsigned int b = 0; b < r; ++b)
          {
            wkw(a, b) = waves[a] * kw[b];
            wmw(a, b) = waves[a] * mw[b];
          }
        dealii::FullMatrix<double> inverse(r), x(r);
        inverse.invert(wmw);
        inverse.mmult(x, wkw);
        for (unsigned int b = 0; b < r; ++b)
        {
          dealii::Vector<double> residual = kw[b];
          for (unsigned int a = 0; a < r; ++a)
            residual.add(-x(a, b), mw[a]);
          EXPECT_LT(residual.l2_norm(), 1e-10 * kw[b].l2_norm() + 1e-12)
              << "(m, n) = (" << m << ", " << l << ")";
        }
        Eigen::MatrixXd k_block(r, r), m_block(r, r);
        for (unsigned int a = 0; a < r; ++a)
          for (unsigned int b = 0; b < r; ++b)
          {
            k_block(a, b) = wkw(a, b);
            m_block(a, b) = wmw(a, b);
          }
        const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> block(k_block, m_block);
        for (unsigned int a = 0; a < r; ++a)
          block_values.push_back(block.eigenvalues()[a]);
      }
    std::sort(block_values.begin(), block_values.end());
    const auto values = testing::sorted_fe_eigenvalues(box, testing::fe_settings(1, mass, n));
    ASSERT_EQ(block_values.size(), values.size()) << "every mode is in one block";
    for (std::size_t k = 0; k < values.size(); ++k)
      EXPECT_NEAR(block_values[k], values[k], 1e-10 * values.back()) << k;
  }
}
} // namespace
} // namespace sphfem

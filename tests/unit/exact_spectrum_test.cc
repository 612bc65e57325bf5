#include <sphfem/core/exact_spectrum.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

namespace sphfem
{
namespace
{
using BC = BoundaryCondition;
using dealii::Point;

const double pi = dealii::numbers::PI;

template <int dim>
using Conditions = std::array<std::array<BoundaryCondition, 2>, dim>;

/// The conditions of the lower and upper face of one direction.
std::array<BoundaryCondition, 2> ends(const BoundaryCondition lower, const BoundaryCondition upper)
{
  return {{lower, upper}};
}

template <int dim>
Conditions<dim> all(const BoundaryCondition condition)
{
  Conditions<dim> conditions;
  for (auto& pair : conditions)
    pair = ends(condition, condition);
  return conditions;
}

unsigned int n_modes(const std::vector<ExactCluster>& clusters)
{
  unsigned int n = 0;
  for (const ExactCluster& cluster : clusters)
    n += cluster.multiplicity;
  return n;
}

/// Expects the clusters to have the eigenvalues `eigenvalues` (relative 1e-13) and the
/// multiplicities `multiplicities`, in this order, from the first.
void expect_clusters(const std::vector<ExactCluster>& clusters,
                     const std::vector<double>& eigenvalues,
                     const std::vector<unsigned int>& multiplicities)
{
  ASSERT_GE(clusters.size(), eigenvalues.size());
  for (std::size_t c = 0; c < eigenvalues.size(); ++c)
  {
    const double lambda = clusters[c].wavenumber * clusters[c].wavenumber;
    EXPECT_NEAR(lambda, eigenvalues[c], 1e-13 * eigenvalues[c]) << "cluster " << c;
    EXPECT_EQ(clusters[c].multiplicity, multiplicities[c]) << "cluster " << c;
  }
}

/// The same for wavenumbers.
void expect_wavenumbers(const std::vector<ExactCluster>& clusters,
                        const std::vector<double>& wavenumbers,
                        const std::vector<unsigned int>& multiplicities)
{
  ASSERT_GE(clusters.size(), wavenumbers.size());
  for (std::size_t c = 0; c < wavenumbers.size(); ++c)
  {
    EXPECT_NEAR(clusters[c].wavenumber, wavenumbers[c], 1e-13 * wavenumbers[c]) << "cluster " << c;
    EXPECT_EQ(clusters[c].multiplicity, multiplicities[c]) << "cluster " << c;
  }
}

template <int dim>
std::vector<Point<dim>> random_points_in_box(const std::array<double, dim>& lengths,
                                             const unsigned int n,
                                             const double margin,
                                             const unsigned int seed)
{
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> unit(margin, 1.0 - margin);
  std::vector<Point<dim>> points(n);
  for (auto& point : points)
    for (unsigned int d = 0; d < dim; ++d)
      point[d] = lengths[d] * unit(generator);
  return points;
}

/// Random unit vectors.
template <int dim>
std::vector<Point<dim>> random_directions(const unsigned int n, const unsigned int seed)
{
  std::mt19937 generator(seed);
  std::normal_distribution<double> normal;
  std::vector<Point<dim>> directions(n);
  for (auto& direction : directions)
  {
    for (unsigned int d = 0; d < dim; ++d)
      direction[d] = normal(generator);
    direction /= direction.norm();
  }
  return directions;
}

/// Random points in the shell r_min R < r < r_max R of the disc or ball of radius R.
template <int dim>
std::vector<Point<dim>> random_points_in_ball(const double radius,
                                              const unsigned int n,
                                              const unsigned int seed,
                                              const double r_min = 0.1,
                                              const double r_max = 0.9)
{
  std::mt19937 generator(seed + 1);
  std::uniform_real_distribution<double> fraction(r_min, r_max);
  std::vector<Point<dim>> points = random_directions<dim>(n, seed);
  for (auto& point : points)
    point *= radius * fraction(generator);
  return points;
}

/// The largest over the cluster's shapes of |-lap_h u - k^2 u| / (k^2 |u|) at `interior` points,
/// with the fourth-order central difference lap_h (step h: truncation ~ (k h)^4 / 90, rounding
/// ~ 1e-16 / (k h)^2, both far below 1e-6 for k h ~ 1e-2).
template <int dim>
double helmholtz_residual(const ExactSpectrum<dim>& spectrum,
                          const ExactCluster& cluster,
                          const std::vector<Point<dim>>& interior)
{
  const double h = 1e-3;
  const double offsets[] = {-2.0, -1.0, 1.0, 2.0};
  const double weights[] = {-1.0 / 12.0, 16.0 / 12.0, 16.0 / 12.0, -1.0 / 12.0};
  const unsigned int per_point = 1 + 4 * dim;
  std::vector<Point<dim>> stencil;
  for (const Point<dim>& p : interior)
  {
    stencil.push_back(p);
    for (unsigned int d = 0; d < dim; ++d)
      for (const double offset : offsets)
      {
        Point<dim> q = p;
        q[d] += offset * h;
        stencil.push_back(q);
      }
  }
  const Eigen::MatrixXd values = spectrum.shapes(cluster, stencil);
  EXPECT_EQ(values.cols(), Eigen::Index(cluster.multiplicity));
  const double lambda = cluster.wavenumber * cluster.wavenumber;
  double worst = 0.0;
  for (Eigen::Index column = 0; column < values.cols(); ++column)
  {
    Eigen::VectorXd u(interior.size()), residual(interior.size());
    for (std::size_t i = 0; i < interior.size(); ++i)
    {
      const Eigen::Index centre = i * per_point;
      double laplacian = 0.0;
      for (unsigned int d = 0; d < dim; ++d)
      {
        laplacian -= 30.0 / 12.0 * values(centre, column);
        for (unsigned int o = 0; o < 4; ++o)
          laplacian += weights[o] * values(centre + 1 + 4 * d + o, column);
      }
      laplacian /= h * h;
      u(i) = values(centre, column);
      residual(i) = -laplacian - lambda * u(i);
    }
    worst = std::max(worst, residual.norm() / (lambda * u.norm()));
  }
  return worst;
}

/// The largest |u| at points of a fixed boundary, over the cluster's shapes.
template <int dim>
double largest_boundary_value(const ExactSpectrum<dim>& spectrum,
                              const ExactCluster& cluster,
                              const std::vector<Point<dim>>& boundary)
{
  return spectrum.shapes(cluster, boundary).cwiseAbs().maxCoeff();
}

/// The largest |du/dn| / (k max |u|) at boundary points with outward normals, by a central
/// difference, over the cluster's shapes.
template <int dim>
double largest_normal_derivative(const ExactSpectrum<dim>& spectrum,
                                 const ExactCluster& cluster,
                                 const std::vector<Point<dim>>& boundary,
                                 const std::vector<Point<dim>>& normals)
{
  const double h = 1e-5;
  std::vector<Point<dim>> outside, inside;
  for (std::size_t i = 0; i < boundary.size(); ++i)
  {
    outside.push_back(boundary[i]);
    outside.back() += h * normals[i];
    inside.push_back(boundary[i]);
    inside.back() -= h * normals[i];
  }
  const Eigen::MatrixXd on = spectrum.shapes(cluster, boundary);
  const Eigen::MatrixXd derivative =
      (spectrum.shapes(cluster, outside) - spectrum.shapes(cluster, inside)) / (2.0 * h);
  double worst = 0.0;
  for (Eigen::Index column = 0; column < on.cols(); ++column)
    worst = std::max(worst, derivative.col(column).cwiseAbs().maxCoeff() /
                                (cluster.wavenumber * on.col(column).cwiseAbs().maxCoeff()));
  return worst;
}

template <int dim>
Eigen::Index shape_rank(const ExactSpectrum<dim>& spectrum,
                        const ExactCluster& cluster,
                        const std::vector<Point<dim>>& interior)
{
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> decomposition(spectrum.shapes(cluster, interior));
  decomposition.setThreshold(1e-10);
  return decomposition.rank();
}

/// Clusters numbered 0, 1, ... with first modes 1, 1 + m_0, ... and strictly increasing
/// wavenumbers (more than the grouping tolerance apart).
void expect_consistent_numbering(const std::vector<ExactCluster>& clusters)
{
  unsigned int next_mode = 1;
  for (std::size_t c = 0; c < clusters.size(); ++c)
  {
    EXPECT_EQ(clusters[c].index, c);
    EXPECT_EQ(clusters[c].first_mode, next_mode);
    EXPECT_GE(clusters[c].multiplicity, 1u);
    if (c > 0)
    {
      EXPECT_GT(clusters[c].wavenumber, clusters[c - 1].wavenumber * (1.0 + 1e-12));
    }
    next_mode += clusters[c].multiplicity;
  }
}

void expect_same_clusters(const std::vector<ExactCluster>& a, const std::vector<ExactCluster>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t c = 0; c < a.size(); ++c)
  {
    EXPECT_EQ(a[c].wavenumber, b[c].wavenumber);
    EXPECT_EQ(a[c].multiplicity, b[c].multiplicity);
    EXPECT_EQ(a[c].first_mode, b[c].first_mode);
    EXPECT_EQ(a[c].index, b[c].index);
  }
}

TEST(ExactSpectrum, FixedUnitSquareHasSumsOfTwoSquares)
{
  const auto square = ExactSpectrum<2>::box({{1.0, 1.0}}, all<2>(BC::fixed));
  EXPECT_FALSE(square.has_rigid_mode());
  EXPECT_TRUE(square.has_shapes());
  EXPECT_EQ(square.n_known_modes(), std::numeric_limits<unsigned int>::max());
  // (1,1); (1,2), (2,1); (2,2); (1,3), (3,1); (2,3), (3,2).
  const auto clusters = square.lowest(8);
  ASSERT_EQ(clusters.size(), 5u);
  expect_clusters(clusters, {2 * pi * pi, 5 * pi * pi, 8 * pi * pi, 10 * pi * pi, 13 * pi * pi},
                  {1, 2, 1, 2, 2});
  EXPECT_EQ(n_modes(clusters), 8u);
  // Whole clusters: modes 1 .. 5 end inside the cluster 10 pi^2 of modes 5 and 6.
  EXPECT_EQ(square.lowest(5).size(), 4u);
  EXPECT_EQ(n_modes(square.lowest(5)), 6u);
  EXPECT_EQ(n_modes(square.lowest(4)), 4u);
  EXPECT_EQ(n_modes(square.lowest(1)), 1u);
}

TEST(ExactSpectrum, BoxWithAFreeFaceHasQuarterWaves)
{
  // [0, 2] x [0, 1], free at x = 2: k_x = (2m - 1) pi / 4, k_y = n pi, so lambda / pi^2 =
  // (2m - 1)^2 / 16 + n^2; (4, 1) and (1, 2) share 65 / 16.
  const std::array<double, 2> lengths{{2.0, 1.0}};
  const auto box =
      ExactSpectrum<2>::box(lengths, {{ends(BC::fixed, BC::free), ends(BC::fixed, BC::fixed)}});
  EXPECT_FALSE(box.has_rigid_mode());
  std::vector<double> eigenvalues;
  for (const double sixteenths : {17.0, 25.0, 41.0, 65.0, 73.0, 89.0, 97.0, 113.0})
    eigenvalues.push_back(sixteenths / 16.0 * pi * pi);
  expect_clusters(box.lowest(9), eigenvalues, {1, 1, 1, 2, 1, 1, 1, 1});

  // Fixed on x = 0, y = 0 and y = 1, zero normal derivative on x = 2.
  std::vector<Point<2>> fixed_faces, free_face, normals;
  for (unsigned int i = 0; i <= 20; ++i)
  {
    const double s = i / 20.0;
    fixed_faces.insert(fixed_faces.end(),
                       {Point<2>(0.0, s), Point<2>(2.0 * s, 0.0), Point<2>(2.0 * s, 1.0)});
    free_face.push_back(Point<2>(2.0, s));
    normals.push_back(Point<2>(1.0, 0.0));
  }
  for (const ExactCluster& cluster : box.lowest(9))
  {
    EXPECT_LT(largest_boundary_value(box, cluster, fixed_faces), 1e-12);
    EXPECT_LT(largest_normal_derivative(box, cluster, free_face, normals), 1e-6);
  }
}

TEST(ExactSpectrum, AllFreeBoxHasRigidModeAndThenTheLongestHalfWave)
{
  const std::array<double, 3> lengths{{1.0, 2.0, 3.0}};
  const auto box = ExactSpectrum<3>::box(lengths, all<3>(BC::free));
  EXPECT_TRUE(box.has_rigid_mode());
  // The rigid mode is not counted: cos(pi z / 3), cos(pi y / 2), cos(pi y / 2) cos(pi z / 3),
  // cos(2 pi z / 3).
  expect_clusters(box.lowest(4), {pi * pi / 9, pi * pi / 4, 13 * pi * pi / 36, 4 * pi * pi / 9},
                  {1, 1, 1, 1});
  EXPECT_EQ(box.lowest(1)[0].first_mode, 1u);
  const auto points = random_points_in_box<3>(lengths, 10, 0.0, 1);
  const Eigen::MatrixXd rigid = box.rigid_mode_shapes(points);
  EXPECT_EQ(rigid.cols(), 1);
  EXPECT_TRUE(rigid.isOnes(0.0));
  // The first mode varies along z only.
  const Eigen::MatrixXd first = box.shapes(box.lowest(1)[0], points);
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_NEAR(first(i, 0), std::cos(pi * points[i][2] / 3.0), 1e-15);
}

TEST(ExactSpectrum, FixedUnitCubeHasSumsOfThreeSquares)
{
  const auto cube = ExactSpectrum<3>::box({{1.0, 1.0, 1.0}}, all<3>(BC::fixed));
  // (1,1,1); (1,1,2) x3; (1,2,2) x3; (1,1,3) x3; (2,2,2); (1,2,3) x6.
  expect_clusters(cube.lowest(17),
                  {3 * pi * pi, 6 * pi * pi, 9 * pi * pi, 11 * pi * pi, 12 * pi * pi, 14 * pi * pi},
                  {1, 3, 3, 3, 1, 6});
  EXPECT_EQ(n_modes(cube.lowest(17)), 17u);
}

TEST(ExactSpectrum, FixedUnitDiscHasTheZerosOfBesselFunctions)
{
  const auto disc = ExactSpectrum<2>::ball(1.0, BC::fixed);
  EXPECT_FALSE(disc.has_rigid_mode());
  // j_01, j_11, j_21, j_02.
  expect_wavenumbers(disc.lowest(6),
                     {2.404825557695773, 3.831705970207512, 5.135622301840683, 5.520078110286311},
                     {1, 2, 2, 1});
  expect_clusters(disc.lowest(6),
                  {5.783185962946784, 14.68197064212389, 26.37461642716339, 30.47126234366209},
                  {1, 2, 2, 1});
  // k = j_mn / R.
  expect_wavenumbers(ExactSpectrum<2>::ball(2.0, BC::fixed).lowest(1), {2.404825557695773 / 2.0},
                     {1});
}

TEST(ExactSpectrum, FreeUnitDiscHasTheZerosOfBesselDerivatives)
{
  const auto disc = ExactSpectrum<2>::ball(1.0, BC::free);
  EXPECT_TRUE(disc.has_rigid_mode());
  // j'_11, j'_21, j'_01 (= j_11, the first zero of J_0' = -J_1 after x = 0).
  expect_wavenumbers(disc.lowest(5), {1.841183781340659, 3.054236928227140, 3.831705970207512},
                     {2, 2, 1});
  EXPECT_EQ(disc.lowest(1)[0].first_mode, 1u);
  // Below the first zero of J_0' (3.83) orders 1 and 2 still have theirs.
  expect_wavenumbers(ExactSpectrum<2>::ball(1.0, BC::free).between(0.0, 3.5),
                     {1.841183781340659, 3.054236928227140}, {2, 2});
}

TEST(ExactSpectrum, FixedUnitBallHasTheZerosOfSphericalBesselFunctions)
{
  const auto ball = ExactSpectrum<3>::ball(1.0, BC::fixed);
  EXPECT_FALSE(ball.has_rigid_mode());
  // j_0 = sin x / x: pi; j_1: 4.4934 (tan x = x); j_2: 5.7635; j_0 again: 2 pi.
  expect_wavenumbers(ball.lowest(10), {pi, 4.493409457909064, 5.763459196894550, 2 * pi},
                     {1, 3, 5, 1});
}

TEST(ExactSpectrum, FreeBallStartsWithDegreeOneAndPutsDegreeZeroThird)
{
  const double radius = 0.5;
  const auto ball = ExactSpectrum<3>::ball(radius, BC::free);
  EXPECT_TRUE(ball.has_rigid_mode());
  const auto clusters = ball.lowest(16);
  ASSERT_GE(clusters.size(), 4u);
  // Degrees 1, 2, 0, 3: the first zero of j_0' = -j_1 (4.4934) lies above those of j_1' and j_2'.
  EXPECT_EQ(clusters[0].multiplicity, 3u);
  EXPECT_EQ(clusters[1].multiplicity, 5u);
  EXPECT_EQ(clusters[2].multiplicity, 1u);
  EXPECT_EQ(clusters[3].multiplicity, 7u);
  // k R = the first zeros of j_1', j_2', j_0' = -j_1, j_3'.
  EXPECT_NEAR(clusters[0].wavenumber * radius, 2.0815759778181006, 1e-13 * 2.08);
  EXPECT_NEAR(clusters[1].wavenumber * radius, 3.3420936573656942, 1e-13 * 3.34);
  EXPECT_NEAR(clusters[2].wavenumber * radius, 4.493409457909064, 1e-13 * 4.49);
  // Below the first zero of j_0' the search does not stop at degree 0.
  EXPECT_EQ(ExactSpectrum<3>::ball(radius, BC::free).between(0.0, 4.0 / radius).size(), 2u);
  // j_1'(x) = 0 where (2 - x^2) sin x = 2 x cos x.
  const double x = clusters[0].wavenumber * radius;
  EXPECT_NEAR((2.0 - x * x) * std::sin(x), 2.0 * x * std::cos(x), 1e-14);
}

TEST(ExactSpectrum, ShapesVanishOnFixedBoundaries)
{
  const std::array<double, 3> lengths{{1.0, 1.5, 0.7}};
  const auto box = ExactSpectrum<3>::box(
      lengths,
      {{ends(BC::fixed, BC::fixed), ends(BC::fixed, BC::free), ends(BC::free, BC::fixed)}});
  // The fixed faces x = 0, x = 1, y = 0 and z = 0.7.
  std::vector<Point<3>> box_faces = random_points_in_box<3>(lengths, 200, 0.0, 2);
  for (std::size_t i = 0; i < box_faces.size(); ++i)
  {
    const unsigned int face = i % 4;
    if (face < 2)
      box_faces[i][0] = face;
    else if (face == 2)
      box_faces[i][1] = 0.0;
    else
      box_faces[i][2] = lengths[2];
  }
  for (const ExactCluster& cluster : box.lowest(30))
    EXPECT_LT(largest_boundary_value(box, cluster, box_faces), 1e-12) << cluster.index;

  const double radius = 1.5;
  const auto disc = ExactSpectrum<2>::ball(radius, BC::fixed);
  std::vector<Point<2>> circle = random_directions<2>(100, 3);
  for (auto& point : circle)
    point *= radius;
  for (const ExactCluster& cluster : disc.lowest(30))
    EXPECT_LT(largest_boundary_value(disc, cluster, circle), 1e-12) << cluster.index;

  const auto ball = ExactSpectrum<3>::ball(0.8, BC::fixed);
  std::vector<Point<3>> sphere = random_directions<3>(100, 4);
  for (auto& point : sphere)
    point *= 0.8;
  for (const ExactCluster& cluster : ball.lowest(60))
    EXPECT_LT(largest_boundary_value(ball, cluster, sphere), 1e-12) << cluster.index;
}

TEST(ExactSpectrum, FreeShapesHaveNoNormalDerivativeOnTheBoundary)
{
  const double radius = 1.3;
  const auto disc = ExactSpectrum<2>::ball(radius, BC::free);
  const std::vector<Point<2>> circle_normals = random_directions<2>(100, 5);
  std::vector<Point<2>> circle;
  for (const auto& normal : circle_normals)
    circle.push_back(radius * normal);
  for (const ExactCluster& cluster : disc.lowest(30))
    EXPECT_LT(largest_normal_derivative(disc, cluster, circle, circle_normals), 1e-6)
        << cluster.index;

  const auto ball = ExactSpectrum<3>::ball(radius, BC::free);
  const std::vector<Point<3>> sphere_normals = random_directions<3>(100, 6);
  std::vector<Point<3>> sphere;
  for (const auto& normal : sphere_normals)
    sphere.push_back(radius * normal);
  for (const ExactCluster& cluster : ball.lowest(60))
    EXPECT_LT(largest_normal_derivative(ball, cluster, sphere, sphere_normals), 1e-6)
        << cluster.index;
}

TEST(ExactSpectrum, ShapesSolveTheHelmholtzEquation)
{
  const std::array<double, 2> rectangle{{1.0, 0.6}};
  const auto box_2d =
      ExactSpectrum<2>::box(rectangle, {{ends(BC::free, BC::fixed), ends(BC::free, BC::free)}});
  const auto rectangle_points = random_points_in_box<2>(rectangle, 50, 0.05, 7);
  for (const ExactCluster& cluster : box_2d.lowest(30))
    EXPECT_LT(helmholtz_residual(box_2d, cluster, rectangle_points), 1e-6) << cluster.index;

  const std::array<double, 3> brick{{1.0, 1.2, 0.9}};
  const auto box_3d = ExactSpectrum<3>::box(
      brick, {{ends(BC::fixed, BC::fixed), ends(BC::fixed, BC::free), ends(BC::free, BC::free)}});
  const auto brick_points = random_points_in_box<3>(brick, 50, 0.05, 8);
  for (const ExactCluster& cluster : box_3d.lowest(30))
    EXPECT_LT(helmholtz_residual(box_3d, cluster, brick_points), 1e-6) << cluster.index;

  for (const BC condition : {BC::fixed, BC::free})
  {
    const auto disc = ExactSpectrum<2>::ball(1.0, condition);
    const auto disc_points = random_points_in_ball<2>(1.0, 50, 9);
    for (const ExactCluster& cluster : disc.lowest(40))
      EXPECT_LT(helmholtz_residual(disc, cluster, disc_points), 1e-6) << cluster.index;

    const auto ball = ExactSpectrum<3>::ball(1.0, condition);
    const auto ball_points = random_points_in_ball<3>(1.0, 50, 10);
    for (const ExactCluster& cluster : ball.lowest(60))
      EXPECT_LT(helmholtz_residual(ball, cluster, ball_points), 1e-6) << cluster.index;
  }
}

TEST(ExactSpectrum, ShapesOfAClusterAreLinearlyIndependent)
{
  unsigned int n_degenerate = 0;
  const auto expect_full_rank = [&](const auto& spectrum, const auto& points, unsigned int n) {
    for (const ExactCluster& cluster : spectrum.lowest(n))
    {
      EXPECT_EQ(shape_rank(spectrum, cluster, points), Eigen::Index(cluster.multiplicity))
          << cluster.index;
      n_degenerate += cluster.multiplicity > 1;
    }
  };
  expect_full_rank(ExactSpectrum<2>::box({{1.0, 1.0}}, all<2>(BC::fixed)),
                   random_points_in_box<2>({{1.0, 1.0}}, 300, 0.0, 11), 30);
  expect_full_rank(ExactSpectrum<3>::box({{1.0, 1.0, 1.0}}, all<3>(BC::free)),
                   random_points_in_box<3>({{1.0, 1.0, 1.0}}, 300, 0.0, 12), 60);
  for (const BC condition : {BC::fixed, BC::free})
  {
    expect_full_rank(ExactSpectrum<2>::ball(1.0, condition),
                     random_points_in_ball<2>(1.0, 300, 13, 0.0, 1.0), 30);
    expect_full_rank(ExactSpectrum<3>::ball(1.0, condition),
                     random_points_in_ball<3>(1.0, 300, 14, 0.0, 1.0), 80);
  }
  // Clusters of up to 2l + 1 = 9 (ball) and 6 (cube) shapes were checked.
  EXPECT_GT(n_degenerate, 30u);
}

TEST(ExactSpectrum, DiscModeCountFollowsWeylsLawWithItsBoundaryTerm)
{
  // N(k) ~ R^2 k^2 / 4 - R k / 2 (fixed), + R k / 2 (free); without the boundary term the
  // count would be off by 2 / (R k), more than the tolerance.
  const double radius = 1.0;
  for (const BC condition : {BC::fixed, BC::free})
  {
    const auto disc = ExactSpectrum<2>::ball(radius, condition);
    const double sign = condition == BC::fixed ? -1.0 : 1.0;
    for (const double k : {20.0, 30.0, 40.0})
    {
      const double weyl = radius * radius * k * k / 4.0 + sign * radius * k / 2.0;
      const double count = n_modes(disc.between(0.0, k));
      EXPECT_NEAR(count / weyl, 1.0, 0.03) << to_string(condition) << " k = " << k;
    }
  }
}

TEST(ExactSpectrum, LowestReturnsWholeClustersNumberedConsecutively)
{
  // lowest(n) of a fresh spectrum is a prefix of the full list, whatever bound n starts from.
  const auto check = [](const auto& make_spectrum) {
    const auto reference = make_spectrum().lowest(200);
    for (unsigned int n = 1; n <= 80; ++n)
    {
      const auto clusters = make_spectrum().lowest(n);
      ASSERT_FALSE(clusters.empty());
      ASSERT_LE(clusters.size(), reference.size());
      expect_same_clusters(clusters, std::vector<ExactCluster>(
                                         reference.begin(), reference.begin() + clusters.size()));
      const ExactCluster& last = clusters.back();
      EXPECT_LE(last.first_mode, n);
      EXPECT_GE(last.first_mode + last.multiplicity - 1, n);
    }
    expect_consistent_numbering(reference);
  };
  check([] { return ExactSpectrum<3>::box({{1.0, 1.0, 2.0}}, all<3>(BC::fixed)); });
  check([] { return ExactSpectrum<2>::box({{1.0, 1.0}}, all<2>(BC::free)); });
  check([] { return ExactSpectrum<2>::ball(1.0, BC::free); });
  check([] { return ExactSpectrum<3>::ball(1.0, BC::fixed); });
}

TEST(ExactSpectrum, BetweenAgreesWithLowest)
{
  const auto check = [](const auto& spectrum, const auto& fresh) {
    const auto lowest = spectrum.lowest(1000);
    ASSERT_GT(lowest.size(), 60u);
    // Everything up to the last wavenumber: exactly the same clusters, from a fresh spectrum.
    expect_same_clusters(fresh.between(0.0, lowest.back().wavenumber), lowest);
    // Bounds on clusters are included.
    expect_same_clusters(fresh.between(lowest[10].wavenumber, lowest[40].wavenumber),
                         std::vector<ExactCluster>(lowest.begin() + 10, lowest.begin() + 41));
    // Bounds between clusters.
    const double low = 0.5 * (lowest[20].wavenumber + lowest[21].wavenumber);
    const double high = 0.5 * (lowest[50].wavenumber + lowest[51].wavenumber);
    expect_same_clusters(spectrum.between(low, high),
                         std::vector<ExactCluster>(lowest.begin() + 21, lowest.begin() + 51));
    EXPECT_TRUE(spectrum.between(high, low).empty());
  };
  const std::array<double, 3> lengths{{1.0, 1.3, 0.8}};
  check(ExactSpectrum<3>::box(lengths, all<3>(BC::fixed)),
        ExactSpectrum<3>::box(lengths, all<3>(BC::fixed)));
  check(ExactSpectrum<2>::ball(1.0, BC::fixed), ExactSpectrum<2>::ball(1.0, BC::fixed));
  check(ExactSpectrum<3>::ball(2.0, BC::free), ExactSpectrum<3>::ball(2.0, BC::free));
}

TEST(ExactSpectrum, ExtendingOrCopyingKeepsTheClusters)
{
  const auto disc = ExactSpectrum<2>::ball(1.0, BC::free);
  const auto first = disc.lowest(5);
  const ExactSpectrum<2> copy = disc;
  const auto many = disc.lowest(600);
  expect_same_clusters(std::vector<ExactCluster>(many.begin(), many.begin() + first.size()), first);
  expect_same_clusters(ExactSpectrum<2>::ball(1.0, BC::free).lowest(600), many);
  expect_same_clusters(copy.lowest(600), many);
  expect_consistent_numbering(many);
  EXPECT_GE(n_modes(many), 600u);

  auto assigned = ExactSpectrum<2>::unknown();
  assigned = disc;
  expect_same_clusters(assigned.lowest(100), disc.lowest(100));
  // A cluster listed by one spectrum gives the same shapes in a fresh one that has not listed it
  // yet.
  const auto points = random_points_in_ball<2>(1.0, 5, 15);
  EXPECT_TRUE(ExactSpectrum<2>::ball(1.0, BC::free).shapes(many[200], points) ==
              disc.shapes(many[200], points));
}

TEST(ExactSpectrum, WavenumberOfAModeIsThatOfItsCluster)
{
  const auto check = [](const auto& spectrum, const auto& fresh) {
    for (const ExactCluster& cluster : spectrum.lowest(100))
      for (unsigned int n = cluster.first_mode; n < cluster.first_mode + cluster.multiplicity; ++n)
        EXPECT_EQ(fresh.wavenumber(n), cluster.wavenumber) << n;
  };
  check(ExactSpectrum<3>::box({{1.0, 1.0, 1.0}}, all<3>(BC::fixed)),
        ExactSpectrum<3>::box({{1.0, 1.0, 1.0}}, all<3>(BC::fixed)));
  check(ExactSpectrum<2>::ball(1.0, BC::fixed), ExactSpectrum<2>::ball(1.0, BC::fixed));
  check(ExactSpectrum<3>::ball(1.0, BC::free), ExactSpectrum<3>::ball(1.0, BC::free));
}

TEST(ExactSpectrum, OneDimensionalBoxReproducesTheBarFormulasBitwise)
{
  const double length = 2.7;
  std::vector<Point<1>> points;
  for (unsigned int i = 0; i <= 13; ++i)
    points.push_back(Point<1>(length * i / 13.0));
  for (const BC lower : {BC::fixed, BC::free})
    for (const BC upper : {BC::fixed, BC::free})
    {
      const auto bar = ExactSpectrum<1>::box({{length}}, {{ends(lower, upper)}});
      EXPECT_EQ(bar.has_rigid_mode(), lower == BC::free && upper == BC::free);
      const auto clusters = bar.lowest(40);
      ASSERT_EQ(clusters.size(), 40u);
      for (unsigned int n = 1; n <= 40; ++n)
      {
        const double expected =
            lower == upper ? n * pi / length : (2.0 * n - 1.0) * pi / (2.0 * length);
        const ExactCluster& cluster = clusters[n - 1];
        EXPECT_EQ(cluster.wavenumber, expected);
        EXPECT_EQ(cluster.multiplicity, 1u);
        EXPECT_EQ(cluster.first_mode, n);
        EXPECT_EQ(cluster.index, n - 1);
        EXPECT_EQ(bar.wavenumber(n), expected);
        const Eigen::MatrixXd shape = bar.shapes(cluster, points);
        ASSERT_EQ(shape.cols(), 1);
        for (std::size_t i = 0; i < points.size(); ++i)
          EXPECT_EQ(shape(i, 0), lower == BC::fixed ? std::sin(expected * points[i][0])
                                                    : std::cos(expected * points[i][0]));
      }
    }
}

TEST(ExactSpectrum, LShapeHasFiveKnownModes)
{
  const double a = 0.5;
  const auto l_shape = ExactSpectrum<2>::l_shape(a);
  EXPECT_EQ(l_shape.n_known_modes(), 5u);
  EXPECT_FALSE(l_shape.has_rigid_mode());
  EXPECT_FALSE(l_shape.has_shapes());
  const auto clusters = l_shape.lowest(10);
  ASSERT_EQ(clusters.size(), 5u);
  expect_clusters(clusters,
                  {9.6397238440219410527 / (a * a), 15.197251926454308 / (a * a),
                   19.739208802178716 / (a * a), 29.521481114144848 / (a * a),
                   31.912635957137752 / (a * a)},
                  {1, 1, 1, 1, 1});
  expect_consistent_numbering(clusters);
  // The third is 2 pi^2 / a^2, the lowest mode of the square of side a.
  EXPECT_NEAR(clusters[2].wavenumber, std::sqrt(2.0) * pi / a, 1e-14);
  EXPECT_EQ(l_shape.wavenumber(5), clusters[4].wavenumber);
  EXPECT_TRUE(std::isnan(l_shape.wavenumber(6)));
  expect_same_clusters(l_shape.between(0.0, std::numeric_limits<double>::infinity()), clusters);
  EXPECT_EQ(l_shape.between(clusters[1].wavenumber, clusters[3].wavenumber).size(), 3u);
  EXPECT_THROW(l_shape.shapes(clusters[0], {Point<2>()}), dealii::ExceptionBase);
}

TEST(ExactSpectrum, LShapeExistsOnlyInTwoDimensions)
{
  EXPECT_THROW(ExactSpectrum<1>::l_shape(1.0), dealii::ExceptionBase);
  EXPECT_THROW(ExactSpectrum<3>::l_shape(1.0), dealii::ExceptionBase);
  EXPECT_THROW(ExactSpectrum<1>::ball(1.0, BC::fixed), dealii::ExceptionBase);
}

TEST(ExactSpectrum, UnknownSpectrumKnowsNothing)
{
  const auto unknown = ExactSpectrum<2>::unknown();
  EXPECT_EQ(unknown.n_known_modes(), 0u);
  EXPECT_FALSE(unknown.has_rigid_mode());
  EXPECT_FALSE(unknown.has_shapes());
  EXPECT_TRUE(unknown.lowest(10).empty());
  EXPECT_TRUE(unknown.between(0.0, 100.0).empty());
  EXPECT_TRUE(std::isnan(unknown.wavenumber(1)));
}
} // namespace
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/method.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/neighbour_list.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/sph/brookshaw_sph.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/cspm.h>
#include <sphfem/sph/fpm.h>
#include <sphfem/sph/mfpm_corrected.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/sph/projection.h>
#include <sphfem/sph/rkpm.h>

#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

template <int dim>
std::array<double, dim> unit_edges()
{
  std::array<double, dim> edges;
  edges.fill(1.0);
  return edges;
}

template <int dim>
ParticleSet<dim> with_ratio(ParticleSet<dim> particles, const double ratio)
{
  particles.set_smoothing_lengths(ratio);
  return particles;
}

template <int dim>
std::vector<double> apply(const dealii::SparseMatrix<double>& matrix,
                          const ParticleSet<dim>& particles,
                          const std::function<double(const dealii::Point<dim>&)>& f)
{
  dealii::Vector<double> values(particles.size()), result(particles.size());
  for (unsigned int j = 0; j < particles.size(); ++j)
    values[j] = f(particles.position[j]);
  matrix.vmult(result, values);
  return {result.begin(), result.end()};
}

/// The d gradient matrices of `ops` applied to f at the particles.
template <int dim>
std::array<std::vector<double>, dim>
apply_gradient(const ParticleOperators<dim>& ops,
               const ParticleSet<dim>& particles,
               const std::function<double(const dealii::Point<dim>&)>& f)
{
  std::array<std::vector<double>, dim> gradient;
  for (unsigned int k = 0; k < dim; ++k)
    gradient[k] = apply<dim>(ops.gradient[k], particles, f);
  return gradient;
}

TEST(ParticleSetInTwoAndThreeDimensions, LatticeHasItsCountsVolumesFacesAndNormals)
{
  const ParticleSet<2> square = ParticleSet<2>::lattice({{1.0, 0.5}}, 11, true);
  ASSERT_EQ(square.size(), 11u * 6u);
  EXPECT_DOUBLE_EQ(square.spacing[0], 0.1);
  EXPECT_DOUBLE_EQ(square.spacing[1], 0.1);
  double total = 0.0;
  for (const double v : square.volume)
    total += v;
  // The trapezoidal weights integrate a constant exactly.
  EXPECT_NEAR(total, 0.5, 1e-14);
  // Particle 0 is the corner (0, 0): faces left and bottom, normal (-1, -1) / sqrt 2.
  EXPECT_EQ(square.faces[0], (1u << 0) | (1u << 2));
  EXPECT_NEAR(square.outward_normal(0)[0], -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(square.outward_normal(0)[1], -std::sqrt(0.5), 1e-15);
  // Particle 5 is on the bottom face only; the last is the corner (1, 0.5).
  EXPECT_EQ(square.faces[5], 1u << 2);
  EXPECT_EQ(square.outward_normal(5)[1], -1.0);
  EXPECT_EQ(square.position.back()[0], 1.0);
  EXPECT_EQ(square.position.back()[1], 0.5);
  EXPECT_EQ(square.faces[12], 0u);

  const ParticleSet<3> cube = ParticleSet<3>::lattice(unit_edges<3>(), 5, false);
  ASSERT_EQ(cube.size(), 125u);
  unsigned int interior = 0;
  for (unsigned int i = 0; i < cube.size(); ++i)
    interior += cube.on_boundary(i) ? 0 : 1;
  EXPECT_EQ(interior, 27u);
  EXPECT_DOUBLE_EQ(cube.volume[0], 0.25 * 0.25 * 0.25);
}

TEST(ParticleSetInTwoAndThreeDimensions, PerturbedMovesOnlyInteriorParticlesWithinTheFraction)
{
  const ParticleSet<2> lattice = ParticleSet<2>::lattice(unit_edges<2>(), 21, false);
  const ParticleSet<2> moved = ParticleSet<2>::perturbed(unit_edges<2>(), 21, 0.3, 4);
  double largest = 0.0;
  for (unsigned int i = 0; i < lattice.size(); ++i)
    for (unsigned int k = 0; k < 2; ++k)
    {
      const double move = std::abs(moved.position[i][k] - lattice.position[i][k]);
      if (lattice.on_boundary(i))
      {
        EXPECT_EQ(move, 0.0);
      }
      largest = std::max(largest, move);
    }
  EXPECT_LE(largest, 0.3 * 0.05);
  EXPECT_GT(largest, 0.25 * 0.05);
}

template <int dim>
void expect_all_pairs_neighbours(const ParticleSet<dim>& particles, const double support)
{
  const NeighbourList<dim> neighbours(particles, support);
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    std::vector<unsigned int> expected{i};
    for (unsigned int j = 0; j < particles.size(); ++j)
      if (j != i && particles.position[i].distance(particles.position[j]) <
                        support * particles.smoothing_length[i])
        expected.push_back(j);
    ASSERT_EQ(std::vector<unsigned int>(neighbours.of(i).begin(), neighbours.of(i).end()), expected)
        << dim << "D, particle " << i;
  }
}

TEST(NeighbourListInTwoAndThreeDimensions, CellListMatchesAllPairs)
{
  expect_all_pairs_neighbours(with_ratio(ParticleSet<2>::perturbed({{1.0, 0.7}}, 23, 0.4, 9), 1.7),
                              2.0);
  expect_all_pairs_neighbours(
      with_ratio(ParticleSet<3>::perturbed(unit_edges<3>(), 9, 0.4, 2), 1.3), 3.0);
}

// On a lattice whose support is a whole number of spacings, neighbours at the support's
// distance are found as the computed distance falls: whichever side of the support, the
// cells' rounding must not put them two cells apart, wherever the set begins (here at every
// column of a lattice, as a rank's share of a larger one).
TEST(NeighbourListInTwoAndThreeDimensions, NeighboursAtTheSupportDistanceOnShiftedLattices)
{
  for (unsigned int first = 0; first < 30; ++first)
  {
    const double shift = first / 40.0 - 1e-12;
    ParticleSet<2> lattice = with_ratio(ParticleSet<2>::lattice({{1.0, 0.75}}, 41, false), 2.0);
    std::vector<unsigned int> kept;
    for (unsigned int i = 0; i < lattice.size(); ++i)
      if (lattice.position[i][0] >= shift)
        kept.push_back(i);
    expect_all_pairs_neighbours(lattice.subset(kept), 2.0);
  }
}

/// W(|y - x_i|) at y for the test's own finite differences.
template <int dim>
double kernel_at(const Kernel& kernel,
                 const dealii::Point<dim>& y,
                 const dealii::Point<dim>& x,
                 const double h)
{
  return kernel.value(y.distance(x), h);
}

template <int dim>
void expect_gradient_and_hessian_of_the_kernel()
{
  const auto kernel = create_kernel("quintic-spline", dim);
  const ParticleSet<dim> particles =
      with_ratio(ParticleSet<dim>::perturbed(unit_edges<dim>(), 9, 0.3, 3), 1.4);
  const NeighbourList<dim> neighbours(particles, kernel->support_factor());
  const unsigned int centre = particles.size() / 2;
  const Neighbourhood<dim> nb(centre, particles, neighbours, *kernel);
  const double h = nb.h, step = 1e-4 * h;
  const double scale = kernel->value(0.0, h) / (h * h);
  for (unsigned int j = 1; j < nb.size(); ++j)
  {
    const dealii::Point<dim> y = particles.position[nb.index[j]];
    const auto W = [&](const dealii::Point<dim>& z) {
      return kernel_at(*kernel, z, nb.position, h);
    };
    for (unsigned int k = 0; k < dim; ++k)
    {
      dealii::Point<dim> plus = y, minus = y;
      plus[k] += step;
      minus[k] -= step;
      EXPECT_NEAR(nb.gradient(j, k), (W(plus) - W(minus)) / (2 * step), 1e-6 * scale * h);
      // The diagonal of the Hessian.
      EXPECT_NEAR(nb.hessian()(j, k), (W(plus) - 2 * W(y) + W(minus)) / (step * step),
                  1e-5 * scale);
    }
    if (dim > 1)
    {
      dealii::Point<dim> pp = y, pm = y, mp = y, mm = y;
      pp[0] += step, pp[1] += step, pm[0] += step, pm[1] -= step;
      mp[0] -= step, mp[1] += step, mm[0] -= step, mm[1] -= step;
      EXPECT_NEAR(nb.hessian()(j, dim), (W(pp) - W(pm) - W(mp) + W(mm)) / (4 * step * step),
                  1e-5 * scale);
    }
  }
}

TEST(NeighbourhoodInTwoAndThreeDimensions, GradientAndHessianOfTheKernelMatchFiniteDifferences)
{
  expect_gradient_and_hessian_of_the_kernel<2>();
  expect_gradient_and_hessian_of_the_kernel<3>();
}

/// The operator families that reproduce quadratics at every particle, boundary included, with
/// their Hessian rows.
template <int dim>
std::vector<
    std::pair<std::string,
              std::function<ParticleOperators<dim>(const ParticleSet<dim>&, const Kernel&)>>>
quadratic_reproducing_kinds()
{
  return {{"fpm", [](const auto& p, const auto& k) { return fpm_operators<dim>(p, k, true); }},
          {"rkpm quadratic",
           [](const auto& p, const auto& k) { return rkpm_operators<dim>(p, k, 2, true); }},
          {"projection {W', W''}",
           [](const auto& p, const auto& k) {
             return projection_operators<dim>(p, k, {{0, 1}, {0, 2}}, 2, true);
           }},
          {"projection m = 3 {W', W'', r^3 W}",
           [](const auto& p, const auto& k) {
             return projection_operators<dim>(p, k, {{0, 1}, {0, 2}, {3, 0, true}}, 3, true);
           }},
          {"mfpm-corrected third-order", [](const auto& p, const auto& k) {
             return third_order_mfpm_operators<dim>(p, k, true);
           }}};
}

template <int dim>
void expect_quadratics_reproduced(const ParticleSet<dim>& particles, const std::string& set_name)
{
  const auto kernel = create_kernel("cubic-spline", dim);
  // u = 1 + x + 2 y - z + x^2 + 3 x y - y^2 + 2 z^2 (the terms the dimension has).
  const auto u = [](const dealii::Point<dim>& x) {
    double value = 1.0 + x[0] + x[0] * x[0];
    if (dim > 1)
      value += 2 * x[1] + 3 * x[0] * x[1] - x[1] * x[1];
    if (dim > 2)
      value += -x[2] + 2 * x[2] * x[2];
    return value;
  };
  const double laplacian = dim == 1 ? 2.0 : dim == 2 ? 0.0 : 4.0;
  // Its second derivatives in the order of n_symmetric(): xx, yy, zz, then xy, xz, yz.
  const std::vector<double> hessian =
      dim == 2 ? std::vector<double>{2, -2, 3} : std::vector<double>{2, -2, 4, 3, 0, 0};
  for (const auto& [name, build] : quadratic_reproducing_kinds<dim>())
  {
    const ParticleOperators<dim> ops = build(particles, *kernel);
    ASSERT_EQ(ops.hessian.size(), hessian.size()) << name;
    for (unsigned int s = 0; s < hessian.size(); ++s)
    {
      const auto second_derivative = apply<dim>(ops.hessian[s], particles, u);
      for (unsigned int i = 0; i < particles.size(); ++i)
        ASSERT_NEAR(second_derivative[i], hessian[s], 1e-9)
            << name << ", " << set_name << ", particle " << i << ", second derivative " << s;
    }
    const auto lap = apply<dim>(ops.laplacian, particles, u);
    const auto gradient = apply_gradient<dim>(ops, particles, u);
    for (unsigned int i = 0; i < particles.size(); ++i)
    {
      const auto& x = particles.position[i];
      const double exact_gradient[3] = {1 + 2 * x[0] + (dim > 1 ? 3 * x[1] : 0.0),
                                        dim > 1 ? 2 + 3 * x[0] - 2 * x[1] : 0.0,
                                        dim > 2 ? -1 + 4 * x[2] : 0.0};
      ASSERT_NEAR(lap[i], laplacian, 1e-9) << name << ", " << set_name << ", particle " << i;
      for (unsigned int k = 0; k < dim; ++k)
        ASSERT_NEAR(gradient[k][i], exact_gradient[k], 1e-10)
            << name << ", " << set_name << ", particle " << i << ", component " << k;
    }
  }
}

/// The sets on which polynomials are differentiated: the 11^2 and 6^3 lattices of the unit
/// square and cube and those lattices perturbed, h = 2 dx (a corner particle of the m = 3
/// expansion needs 9 (2D) or 19 (3D) neighbours).
template <int dim>
std::vector<std::pair<std::string, ParticleSet<dim>>> reproduction_sets()
{
  const unsigned int n = dim == 2 ? 11 : 6;
  const double perturbation = dim == 2 ? 0.3 : 0.25;
  const std::string d = std::to_string(dim) + "D ";
  return {
      {d + "lattice", with_ratio(ParticleSet<dim>::lattice(unit_edges<dim>(), n, false), 2.0)},
      {d + "perturbed",
       with_ratio(ParticleSet<dim>::perturbed(unit_edges<dim>(), n, perturbation, dim - 1), 2.0)}};
}

TEST(ParticleOperatorsInTwoAndThreeDimensions, ProjectionKindsReproduceQuadraticsAtEveryParticle)
{
  for (const auto& [name, particles] : reproduction_sets<2>())
    expect_quadratics_reproduced(particles, name);
  for (const auto& [name, particles] : reproduction_sets<3>())
    expect_quadratics_reproduced(particles, name);
}

/// The third-order MFPM differentiates every cubic exactly at every particle, boundary and
/// corners included: its Laplacian is second order everywhere (formulas section 9).
template <int dim>
void expect_cubics_reproduced(const ParticleSet<dim>& particles, const std::string& set_name)
{
  const auto kernel = create_kernel("cubic-spline", dim);
  // u = x^3 - 2 x^2 y + x y z + 3 y^3 - z^3 + x^2 + y (the terms the dimension has); the
  // exact gradient and Laplacian below.
  const auto u = [](const dealii::Point<dim>& x) {
    const double y = dim > 1 ? x[1] : 0.0, z = dim > 2 ? x[2] : 0.0;
    return std::pow(x[0], 3) - 2 * x[0] * x[0] * y + x[0] * y * z + 3 * std::pow(y, 3) -
           std::pow(z, 3) + x[0] * x[0] + y;
  };
  const ParticleOperators<dim> ops = third_order_mfpm_operators<dim>(particles, *kernel);
  const auto lap = apply<dim>(ops.laplacian, particles, u);
  const auto gradient = apply_gradient<dim>(ops, particles, u);
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const auto& p = particles.position[i];
    const double x = p[0], y = dim > 1 ? p[1] : 0.0, z = dim > 2 ? p[2] : 0.0;
    const double exact_gradient[3] = {3 * x * x - 4 * x * y + y * z + 2 * x,
                                      -2 * x * x + x * z + 9 * y * y + 1, x * y - 3 * z * z};
    const double exact_laplacian =
        6 * x - 4 * y + 2 + (dim > 1 ? 18 * y : 0.0) + (dim > 2 ? -6 * z : 0.0);
    ASSERT_NEAR(lap[i], exact_laplacian, 1e-8) << set_name << ", particle " << i << " " << p;
    for (unsigned int k = 0; k < dim; ++k)
      ASSERT_NEAR(gradient[k][i], exact_gradient[k], 1e-9)
          << set_name << ", particle " << i << " " << p << ", component " << k;
  }
}

TEST(ParticleOperatorsInTwoAndThreeDimensions, ThirdOrderMfpmReproducesCubicsAtEveryParticle)
{
  for (const auto& [name, particles] : reproduction_sets<2>())
    expect_cubics_reproduced(particles, name);
  for (const auto& [name, particles] : reproduction_sets<3>())
    expect_cubics_reproduced(particles, name);
}

// On the bar the d-dimensional functions span {W, W', q^2 W'}: the same operators as the 1D
// third-order construction, lattice and perturbed.
TEST(ParticleOperatorsInTwoAndThreeDimensions, ThirdOrderMfpmOnTheBarIsTheBarsConstruction)
{
  const auto kernel = create_kernel("cubic-spline", 1);
  for (const auto& particles : {with_ratio(ParticleSet<1>::lattice({{1.0}}, 31, false), 2.0),
                                with_ratio(ParticleSet<1>::perturbed({{1.0}}, 31, 0.3, 4), 3.0)})
  {
    const auto general = third_order_mfpm_operators<1>(particles, *kernel);
    const auto bar = mfpm_corrected_operators(particles, *kernel, MfpmCorrection::third_order);
    for (unsigned int i = 0; i < particles.size(); ++i)
      for (unsigned int j = 0; j < particles.size(); ++j)
      {
        const double scale = 1.0 / std::pow(particles.spacing[0], 2);
        ASSERT_NEAR(general.laplacian.el(i, j), bar.laplacian.el(i, j), 1e-11 * scale) << i << j;
        ASSERT_NEAR(general.gradient[0].el(i, j), bar.gradient[0].el(i, j), 1e-11 * scale)
            << i << " " << j;
      }
  }
}

TEST(ParticleOperatorsInTwoAndThreeDimensions, CorrectedGradientsAreExactForLinearFields)
{
  const auto kernel = create_kernel("wendland-c2", 2);
  const ParticleSet<2> particles =
      with_ratio(ParticleSet<2>::perturbed(unit_edges<2>(), 13, 0.3, 6), 1.5);
  const auto linear = [](const dealii::Point<2>& x) { return 0.5 - 2 * x[0] + 3 * x[1]; };
  for (const auto& ops : {cspm_operators<2>(particles, *kernel, CspmSecondDerivativeKernel::W),
                          rkpm_operators<2>(particles, *kernel, 1)})
  {
    const auto gx = apply<2>(ops.gradient[0], particles, linear);
    const auto gy = apply<2>(ops.gradient[1], particles, linear);
    for (unsigned int i = 0; i < particles.size(); ++i)
    {
      ASSERT_NEAR(gx[i], -2.0, 1e-11) << "particle " << i;
      ASSERT_NEAR(gy[i], 3.0, 1e-11) << "particle " << i;
    }
  }
}

/// The interior rows applied to cos(k . x) and sin(k . x) at a particle far from the boundary
/// of a 2D lattice (dx = 1, V = 1): the closed-form symbols of formulas section 9.
struct Symbol2d
{
  std::string name;
  std::function<ParticleOperators<2>(const ParticleSet<2>&, const Kernel&)> build;
  /// lambda(k) = -(symbol of the Laplacian), from lattice sums over the offsets r.
  std::function<double(const Kernel&, double h, const dealii::Tensor<1, 2>& k)> lambda;
};

/// sum over the lattice offsets r != 0 within the support of term(r).
double offset_sum(const Kernel& kernel,
                  const double h,
                  const std::function<double(const dealii::Tensor<1, 2>&)>& term)
{
  const int reach = std::ceil(kernel.support_factor() * h);
  double sum = 0.0;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b)
      if (a != 0 || b != 0)
        sum += term(dealii::Tensor<1, 2>({double(a), double(b)}));
  return sum;
}

/// The Hessian of W at r, from the radial derivatives (formulas section 9).
std::array<double, 3> hessian_of(const Kernel& W, const double h, const dealii::Tensor<1, 2>& r)
{
  const double d = r.norm(), w1 = W.first_derivative(d, h), w2 = W.second_derivative(d, h);
  const double ex = r[0] / d, ey = r[1] / d;
  return {{w2 * ex * ex + w1 / d * (1 - ex * ex), w2 * ey * ey + w1 / d * (1 - ey * ey),
           (w2 - w1 / d) * ex * ey}};
}

const std::vector<Symbol2d> symbols_2d = {
    {"brookshaw",
     [](const ParticleSet<2>& p, const Kernel& k) { return brookshaw_operators<2>(p, k); },
     [](const Kernel& W, const double h, const dealii::Tensor<1, 2>& k) {
       return 2 * offset_sum(W, h, [&](const dealii::Tensor<1, 2>& r) {
                return (1 - std::cos(k * r)) * std::abs(W.first_derivative(r.norm(), h)) / r.norm();
              });
     }},
    {"classical_direct",
     [](const ParticleSet<2>& p, const Kernel& k) {
       return classical_sph_operators<2>(p, k, ClassicalSecondDerivative::direct);
     },
     [](const Kernel& W, const double h, const dealii::Tensor<1, 2>& k) {
       return offset_sum(W, h, [&](const dealii::Tensor<1, 2>& r) {
         const auto H = hessian_of(W, h, r);
         return (1 - std::cos(k * r)) * (H[0] + H[1]);
       });
     }},
    {"projection_hessian",
     [](const ParticleSet<2>& p, const Kernel& k) {
       return projection_operators<2>(p, k, {{0, 1}, {0, 2}}, 2);
     },
     [](const Kernel& W, const double h, const dealii::Tensor<1, 2>& k) {
       // In the interior the even unknowns (u_xx, u_yy, u_xy) decouple from the odd ones:
       // M c = b with M_cl = sum_r H_c(r) r^alpha_l / alpha_l!, b_c = sum_r H_c(r) (cos - 1).
       Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
       Eigen::Vector3d b = Eigen::Vector3d::Zero();
       offset_sum(W, h, [&](const dealii::Tensor<1, 2>& r) {
         const auto H = hessian_of(W, h, r);
         const double taylor[3] = {0.5 * r[0] * r[0], 0.5 * r[1] * r[1], r[0] * r[1]};
         for (unsigned int c = 0; c < 3; ++c)
         {
           for (unsigned int l = 0; l < 3; ++l)
             M(c, l) += H[c] * taylor[l];
           b[c] += H[c] * (std::cos(k * r) - 1);
         }
         return 0.0;
       });
       const Eigen::Vector3d second = M.lu().solve(b);
       return -(second[0] + second[1]);
     }}};

TEST(FourierSymbolInTwoDimensions, InteriorRowsMatchTheClosedFormAlongTheAxisAndTheDiagonal)
{
  const unsigned int n = 31;
  for (const std::string kernel_name : {"cubic-spline", "wendland-c4"})
  {
    const auto kernel = create_kernel(kernel_name, 2);
    for (const double ratio : {1.3, 2.0})
    {
      ParticleSet<2> particles = ParticleSet<2>::lattice({{n - 1.0, n - 1.0}}, n, false);
      particles.set_smoothing_lengths(ratio);
      const unsigned int centre = (n / 2) * n + n / 2;
      for (const auto& symbol : symbols_2d)
      {
        const ParticleOperators<2> ops = symbol.build(particles, *kernel);
        for (const double theta : {0.3, 1.1, 2.0, pi})
          for (const dealii::Tensor<1, 2> k :
               {dealii::Tensor<1, 2>({theta, 0.0}), dealii::Tensor<1, 2>({theta, theta})})
          {
            const dealii::Point<2> x0 = particles.position[centre];
            const auto of_cos = apply<2>(ops.laplacian, particles, [&](const dealii::Point<2>& x) {
              return std::cos(k * (x - x0));
            });
            const auto of_sin = apply<2>(ops.laplacian, particles, [&](const dealii::Point<2>& x) {
              return std::sin(k * (x - x0));
            });
            const double expected = symbol.lambda(*kernel, particles.smoothing_length[centre], k);
            const double scale = std::max(1.0, std::abs(expected));
            EXPECT_NEAR(-of_cos[centre], expected, 1e-12 * scale)
                << symbol.name << ", " << kernel_name << ", h = " << ratio << ", k = " << k;
            // A symmetric neighbourhood: the odd part vanishes.
            EXPECT_NEAR(of_sin[centre], 0.0, 1e-12 * scale) << symbol.name;
          }
      }
    }
  }
}

TEST(FourierSymbolInTwoDimensions, ProjectionOnTheHessianIsNegativeAtTheCheckerboard)
{
  // The independent implementation's figure: -0.19 at k dx = (pi, pi) for h = 1.5 dx.
  const auto kernel = create_kernel("cubic-spline", 2);
  const Symbol2d& projection = symbols_2d[2];
  const double lambda = projection.lambda(*kernel, 1.5, dealii::Tensor<1, 2>({pi, pi}));
  EXPECT_NEAR(lambda, -0.19, 0.005);
  for (double theta = 0.1; theta <= pi; theta += 0.1)
    EXPECT_GE(symbols_2d[0].lambda(*kernel, 1.5, dealii::Tensor<1, 2>({theta, theta})), 0.0);
}

// With mirror boundaries on the fixed square, every particle of a lattice has the complete
// neighbourhood of the interior and the odd extension of sin(m pi x) sin(l pi y) is that sine:
// the spectrum is the interior symbol sampled at k dx = pi (m, l) / (n - 1), m, l = 1 .. n - 2,
// negative values included (mirror particles alone cannot cure a negative symbol).
TEST(FourierSymbolInTwoDimensions, MirrorSpectrumOnTheSquareIsTheSampledSymbol)
{
  const unsigned int n = 11;
  const double dx = 1.0 / (n - 1);
  const auto kernel = create_kernel("cubic-spline", 2);
  const std::map<std::string, std::map<std::string, std::string>> kinds = {
      {"brookshaw", {{"Kind", "sph-brookshaw"}}},
      {"classical_direct", {{"Kind", "sph-classical"}, {"Second derivative", "direct"}}},
      {"projection_hessian",
       {{"Kind", "projection"}, {"Taylor order", "2"}, {"Projection functions", "W', W''"}}}};
  for (const auto& symbol : symbols_2d)
    for (const double ratio : {1.5, 2.0})
    {
      std::map<std::string, std::string> entries = kinds.at(symbol.name);
      const std::string kind = entries.at("Kind");
      entries.erase("Kind");
      entries["Number of particles"] = std::to_string(n);
      entries["Smoothing length ratio"] = std::to_string(ratio);
      entries["Boundary treatment"] = "mirror";
      const auto method = create_method<2>(kind, entries);
      std::vector<double> computed;
      for (const auto& lambda : compute_all_eigenvalues(method->eigenproblem(Domain<2>(), n - 1)))
      {
        EXPECT_NEAR(lambda.imag(), 0.0, 1e-9 * std::abs(lambda)) << symbol.name;
        computed.push_back(lambda.real());
      }
      std::vector<double> sampled;
      for (unsigned int m = 1; m + 1 < n; ++m)
        for (unsigned int l = 1; l + 1 < n; ++l)
          sampled.push_back(
              symbol.lambda(*kernel, ratio, dealii::Tensor<1, 2>({pi * m * dx, pi * l * dx})) /
              (dx * dx));
      std::sort(computed.begin(), computed.end());
      std::sort(sampled.begin(), sampled.end());
      ASSERT_EQ(computed.size(), sampled.size());
      const double scale = std::max(std::abs(sampled.front()), std::abs(sampled.back()));
      for (std::size_t i = 0; i < sampled.size(); ++i)
        EXPECT_NEAR(computed[i], sampled[i], 1e-10 * scale) << symbol.name << ", h = " << ratio;
    }
}

/// The eigenvalues of -lap_h on the fixed unit square, from the registered kind.
std::vector<std::complex<double>>
square_eigenvalues(const std::string& kind, const unsigned int n, const double ratio)
{
  const Domain<2> square;
  const auto method = create_method<2>(kind, {{"Number of particles", std::to_string(n)},
                                              {"Smoothing length ratio", std::to_string(ratio)}});
  return compute_all_eigenvalues(method->eigenproblem(square, n - 1));
}

struct SpectrumCounts
{
  unsigned int negative_real = 0, complex = 0;
  double lowest_real = 1e300, smallest_positive = 1e300;
};

SpectrumCounts counts_of(const std::vector<std::complex<double>>& eigenvalues)
{
  SpectrumCounts counts;
  double largest = 0.0;
  for (const auto& lambda : eigenvalues)
    largest = std::max(largest, std::abs(lambda));
  for (const auto& lambda : eigenvalues)
  {
    counts.negative_real += lambda.real() < 0 ? 1 : 0;
    // Not the round-off splitting of a repeated real eigenvalue.
    counts.complex += std::abs(lambda.imag()) > 1e-10 * largest ? 1 : 0;
    counts.lowest_real = std::min(counts.lowest_real, lambda.real());
    if (lambda.real() > 0)
      counts.smallest_positive = std::min(counts.smallest_positive, lambda.real());
  }
  return counts;
}

// The seed's {W, W'} carried to 2D (W, grad W and W times the traceless quadratic harmonics):
// it reproduces quadratics (above), and on the square its spectrum stays real and positive at
// every smoothing length of the stability map, with lambda_1 converging at 2.
TEST(ParticleSpectrumOnTheSquare, MfpmIsRealAndPositiveAtEverySmoothingLength)
{
  for (const double ratio : {1.2, 1.5, 2.0, 2.5, 3.0})
  {
    const SpectrumCounts counts = counts_of(square_eigenvalues("mfpm", 21, ratio));
    EXPECT_EQ(counts.negative_real, 0u) << ratio;
    EXPECT_EQ(counts.complex, 0u) << ratio;
  }
  const double exact = 2 * pi * pi;
  const double e21 = 1 - counts_of(square_eigenvalues("mfpm", 21, 1.5)).smallest_positive / exact;
  const double e41 = 1 - counts_of(square_eigenvalues("mfpm", 41, 1.5)).smallest_positive / exact;
  EXPECT_NEAR(std::log(e21 / e41) / std::log(2.0), 2.0, 0.1);
}

// The numbers an independent implementation found on the fixed unit square, 21 x 21 lattice,
// cubic spline, volumes dx^2, truncated boundary.
TEST(ParticleSpectrumOnTheSquare, ReproducesTheIndependentImplementation)
{
  const double exact = 2 * pi * pi;
  // Brookshaw: clean, but first order at the boundary.
  const double brookshaw_ratios[3] = {0.888, 0.953, 0.981};
  const unsigned int sizes[3] = {11, 21, 41};
  for (unsigned int s = 0; s < 3; ++s)
  {
    const SpectrumCounts counts = counts_of(square_eigenvalues("sph-brookshaw", sizes[s], 1.5));
    EXPECT_EQ(counts.negative_real, 0u);
    EXPECT_EQ(counts.complex, 0u);
    EXPECT_NEAR(counts.smallest_positive / exact, brookshaw_ratios[s], 5e-4) << sizes[s];
  }
  // Liu's FPM: consistent, and its spectrum unusable.
  const SpectrumCounts fpm_15 = counts_of(square_eigenvalues("fpm", 21, 1.5));
  EXPECT_EQ(fpm_15.negative_real, 3u);
  EXPECT_EQ(fpm_15.complex, 18u);
  EXPECT_EQ(counts_of(square_eigenvalues("fpm", 21, 3.0)).negative_real, 52u);
  const SpectrumCounts fpm_25 = counts_of(square_eigenvalues("fpm", 21, 2.5));
  EXPECT_EQ(fpm_25.negative_real, 0u);
  EXPECT_NEAR(fpm_25.smallest_positive, 0.53, 0.005);
  // The difference-form projection on {grad W, hess W}.
  const SpectrumCounts projection_15 = counts_of(square_eigenvalues("projection", 21, 1.5));
  EXPECT_EQ(projection_15.negative_real, 87u);
  EXPECT_NEAR(projection_15.lowest_real, -424, 1.0);
  const SpectrumCounts projection_2 = counts_of(square_eigenvalues("projection", 21, 2.0));
  EXPECT_EQ(projection_2.negative_real, 111u);
  EXPECT_NEAR(projection_2.lowest_real, -1317, 1.0);
}
/// The sorted eigenvalues of `method` on the unit box `domain` at n - 1 intervals per edge,
/// and its interior symbol divided by dx^2, sorted, at the wave vectors k dx = step (first +
/// m_1, ..., first + m_d), m_k = 0 .. count - 1.
template <int dim>
std::pair<std::vector<double>, std::vector<double>>
spectrum_and_sampled_symbol(const Method<dim>& method,
                            const Domain<dim>& domain,
                            const unsigned int n,
                            const unsigned int count,
                            const unsigned int first,
                            const double step)
{
  const double dx = 1.0 / (n - 1);
  std::vector<double> computed;
  for (const auto& lambda : compute_all_eigenvalues(method.eigenproblem(domain, n - 1)))
  {
    EXPECT_NEAR(lambda.imag(), 0.0, 1e-9 * std::abs(lambda) + 1e-9);
    computed.push_back(lambda.real());
  }
  std::vector<dealii::Tensor<1, dim>> k_dx;
  unsigned int total = 1;
  for (unsigned int d = 0; d < dim; ++d)
    total *= count;
  for (unsigned int index = 0; index < total; ++index)
  {
    dealii::Tensor<1, dim> k;
    for (unsigned int d = 0, rest = index; d < dim; ++d, rest /= count)
      k[d] = step * (first + rest % count);
    k_dx.push_back(k);
  }
  std::vector<double> sampled =
      dynamic_cast<const InteriorSymbol<dim>&>(method).interior_symbol(k_dx);
  for (double& lambda : sampled)
    lambda /= dx * dx;
  std::sort(computed.begin(), computed.end());
  std::sort(sampled.begin(), sampled.end());
  return {computed, sampled};
}

template <int dim>
void expect_spectrum_is_the_sampled_symbol(const unsigned int n)
{
  const std::vector<std::map<std::string, std::string>> configurations = {
      {{"Kind", "sph-brookshaw"}, {"Boundary treatment", "mirror"}},
      {{"Kind", "sph-classical"},
       {"Second derivative", "direct"},
       {"Boundary treatment", "mirror"}},
      {{"Kind", "cspm"}, {"Boundary treatment", "mirror"}},
      {{"Kind", "mfpm"}, {"Boundary treatment", "mirror"}, {"Kernel", "wendland-c2"}},
      {{"Kind", "mfpm-corrected"},
       {"Boundary treatment", "mirror"},
       {"Smoothing length ratio", "2.5"}},
      {{"Kind", "fem"}, {"Mass matrix", "consistent"}},
      {{"Kind", "fem"}, {"Mass matrix", "lumped"}},
      {{"Kind", "fem"}, {"Mass matrix", "spectral-element"}}};
  for (auto entries : configurations)
  {
    const std::string kind = entries.at("Kind");
    entries.erase("Kind");
    entries[kind == "fem" ? "Number of elements" : "Number of particles"] =
        std::to_string(kind == "fem" ? n - 1 : n);
    const auto method = create_method<dim>(kind, entries);
    // The sines sin(m pi x / L), m = 1 .. n - 2, per direction.
    const auto [computed, sampled] =
        spectrum_and_sampled_symbol(*method, Domain<dim>(), n, n - 2, 1, pi / (n - 1));
    ASSERT_EQ(computed.size(), sampled.size()) << kind;
    const double scale = std::max(std::abs(sampled.front()), std::abs(sampled.back()));
    for (std::size_t i = 0; i < sampled.size(); ++i)
      ASSERT_NEAR(computed[i], sampled[i], 1e-10 * scale) << method->description(Domain<dim>());
  }
}

// What the dispersion study draws is each method's spectrum on the fixed box: the sines
// diagonalise translation-invariant interior equations, so with mirror particles (every row
// an interior row) and for FE_Q(1) on the uniform mesh the eigenvalues are the symbol sampled
// at k dx = pi (m_1, ..., m_d) / (n - 1); for the elements the closed form of the tensor sum,
// for the particles the centre row of a lattice of their own. On the bar, the square and the
// cube.
TEST(InteriorSymbol, IsTheSpectrumOnTheBoxWithMirrorParticlesAndForLinearElements)
{
  expect_spectrum_is_the_sampled_symbol<1>(21);
  expect_spectrum_is_the_sampled_symbol<2>(11);
  expect_spectrum_is_the_sampled_symbol<3>(6);
}

/// Every kind's eigenvalues on the periodic unit box of n - 1 spacings per edge against its
/// interior symbol at the lattice's wave vectors.
template <int dim>
void expect_periodic_spectrum_is_the_symbol(const unsigned int n)
{
  Domain<dim> torus;
  torus.conditions.assign(2 * dim, BoundaryCondition::periodic);
  const std::vector<std::map<std::string, std::string>> configurations = {
      {{"Kind", "sph-brookshaw"}},
      {{"Kind", "sph-classical"}},
      {{"Kind", "sph-classical"}, {"Second derivative", "direct"}},
      {{"Kind", "cspm"}, {"Kernel", "wendland-c2"}},
      {{"Kind", "fpm"}},
      {{"Kind", "rkpm"}},
      {{"Kind", "mfpm"}},
      {{"Kind", "mfpm-corrected"}, {"Smoothing length ratio", "2"}},
      {{"Kind", "projection"}},
      // The mirror treatment of the other faces has nothing to mirror on a torus.
      {{"Kind", "cspm"}, {"Boundary treatment", "mirror"}}};
  for (auto entries : configurations)
  {
    const std::string kind = entries.at("Kind");
    entries.erase("Kind");
    entries["Number of particles"] = std::to_string(n);
    const auto method = create_method<dim>(kind, entries);
    // The plane waves e^{i 2 pi m x / L}, m = 0 .. n - 2, per direction.
    const auto [computed, sampled] =
        spectrum_and_sampled_symbol(*method, torus, n, n - 1, 0, 2 * pi / (n - 1));
    ASSERT_EQ(computed.size(), sampled.size()) << kind;
    const double scale = std::max(std::abs(sampled.front()), std::abs(sampled.back()));
    for (std::size_t i = 0; i < sampled.size(); ++i)
      ASSERT_NEAR(computed[i], sampled[i], 1e-10 * scale)
          << method->description(torus) << ", eigenvalue " << i;
  }
}

// On a periodic lattice every particle is an interior one and every row a translate of every
// other: the plane waves e^{i k . x} diagonalise each kind's operator, whatever it does at a
// boundary, and its eigenvalues are its interior symbol at the lattice's wave vectors, the
// zero of the constant included.
TEST(InteriorSymbol, IsTheSpectrumOfEveryKindOnThePeriodicBox)
{
  expect_periodic_spectrum_is_the_symbol<1>(21);
  expect_periodic_spectrum_is_the_symbol<2>(13);
  expect_periodic_spectrum_is_the_symbol<3>(10);
}

// Long waves are exact: omega_h / omega -> 1 as k dx -> 0 along the axis and the diagonal, at
// second order, for every kind that differentiates quadratics exactly in the interior;
// Brookshaw's lattice sum of r r^T W' / |r| is not the identity its integral is, so its long
// waves keep a relative error in lambda of about 9e-4 (cubic spline, h = 2 dx). FE_Q(2) and
// perturbed particles have no single symbol.
TEST(InteriorSymbol, LongWavesAreExactAtSecondOrder)
{
  const auto brookshaw = create_method<2>("sph-brookshaw");
  const double limit = dynamic_cast<const InteriorSymbol<2>&>(*brookshaw)
                           .interior_symbol({dealii::Tensor<1, 2>({1e-3, 0.0})})[0] /
                       1e-6;
  EXPECT_GT(std::abs(limit - 1.0), 5e-4);
  EXPECT_LT(std::abs(limit - 1.0), 2e-3);
  for (const std::string kind : {"cspm", "mfpm", "mfpm-corrected", "projection"})
  {
    const auto method = create_method<2>(kind);
    const auto& symbol = dynamic_cast<const InteriorSymbol<2>&>(*method);
    for (const auto& unit :
         {dealii::Tensor<1, 2>({1.0, 0.0}), dealii::Tensor<1, 2>({std::sqrt(0.5), std::sqrt(0.5)})})
    {
      const std::vector<double> lambda = symbol.interior_symbol({0.1 * unit, 0.05 * unit});
      const double e1 = std::abs(lambda[0] / 0.01 - 1.0), e2 = std::abs(lambda[1] / 0.0025 - 1.0);
      EXPECT_LT(e1, 0.02) << kind;
      EXPECT_NEAR(std::log(e1 / e2) / std::log(2.0), 2.0, 0.05) << kind;
    }
  }
  const auto perturbed = create_method<2>("cspm", {{"Particle distribution", "perturbed"}});
  EXPECT_THROW(dynamic_cast<const InteriorSymbol<2>&>(*perturbed).interior_symbol({}), InputError);
  const auto quadratic = create_method<2>("fem", {{"Degree", "2"}});
  EXPECT_THROW(dynamic_cast<const InteriorSymbol<2>&>(*quadratic).interior_symbol({}), InputError);
}

} // namespace
} // namespace sphfem

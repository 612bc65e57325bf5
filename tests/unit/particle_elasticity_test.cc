#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/static_problem.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/sph/fpm.h>
#include <sphfem/sph/mfpm_corrected.h>
#include <sphfem/sph/particle_operators.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include "lattice_offsets.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace sphfem
{
namespace
{
using BC = BoundaryCondition;
const double pi = dealii::numbers::PI;
// lambda / mu for nu = 0.3 (plane strain in 2D).
const double lame_ratio = 2 * 0.3 / (1 - 2 * 0.3);

template <int dim>
Domain<dim> elastic_box(const std::array<double, dim>& lengths, const std::vector<BC>& faces)
{
  Domain<dim> domain;
  domain.edge_lengths = lengths;
  domain.conditions = faces;
  domain.equation = make_elasticity<dim>(1.0, 0.3, PlaneState::strain);
  return domain;
}

/// Every eigenvalue of `method` on `domain`, the real parts, increasing.
template <int dim>
std::vector<double> sorted_eigenvalues(const Method<dim>& method, const Domain<dim>& domain)
{
  method.check(domain);
  std::vector<double> values;
  for (const auto& lambda :
       compute_all_eigenvalues(method.eigenproblem(domain, method.resolution(domain))))
    values.push_back(lambda.real());
  std::sort(values.begin(), values.end());
  return values;
}

/// s(k) = -sum_j V_j sin(k . r_j) grad W(r_j) over the offsets r_j of a lattice of spacing 1
/// (V_j = 1), by the kernel's radial derivative alone: G u = i s u for u = e^(i k . x), s ~ k
/// for long waves; with `corrected`, divided by the lattice's moment -sum_j V_j W'(|r_j|)
/// r_j,x^2 / |r_j| (L_i of Bonet and Lok, a multiple of the identity on a lattice).
template <int dim>
dealii::Tensor<1, dim>
lattice_symbol(const dealii::Tensor<1, dim>& k, const double h, const bool corrected)
{
  const auto kernel = create_kernel("cubic-spline", dim);
  const int reach = std::ceil(kernel->support_factor() * h);
  dealii::Tensor<1, dim> s;
  double moment = 0.0;
  for_each_lattice_offset<dim>(reach, [&](const dealii::Tensor<1, dim>& r, const double distance) {
    const dealii::Tensor<1, dim> gradient = kernel->first_derivative(distance, h) / distance * r;
    s -= std::sin(k * r) * gradient;
    moment -= gradient[0] * r[0];
  });
  return corrected ? s / moment : s;
}

/// Brookshaw's Laplacian symbol, sum_j V_j (-2 W'(|r_j|) / |r_j|) (1 - cos(k . r_j)), on the
/// lattice of spacing 1.
template <int dim>
double brookshaw_symbol(const dealii::Tensor<1, dim>& k, const double h)
{
  const auto kernel = create_kernel("cubic-spline", dim);
  const int reach = std::ceil(kernel->support_factor() * h);
  double symbol = 0.0;
  for_each_lattice_offset<dim>(reach, [&](const dealii::Tensor<1, dim>& r, const double distance) {
    symbol += -2 * kernel->first_derivative(distance, h) / distance * (1 - std::cos(k * r));
  });
  return symbol;
}

/// The eigenvalues (omega / c_S)^2 of a periodic lattice of N x ... x N particles of spacing 1
/// for a form whose S and P eigenvalues at k = 2 pi m / N are `branches(k)`, the S one dim - 1
/// times.
template <int dim, typename Branches>
std::vector<double> periodic_lattice_spectrum(const unsigned int N, const Branches& branches)
{
  std::vector<double> values;
  for_each_periodic_wave<dim>(N, [&](const dealii::Tensor<1, dim>& k) {
    const auto [s_branch, p_branch] = branches(k);
    for (unsigned int branch = 0; branch + 1 < dim; ++branch)
      values.push_back(s_branch);
    values.push_back(p_branch);
  });
  std::sort(values.begin(), values.end());
  return values;
}

/// Those of a nested form whose both steps act as i s(k): |s|^2 on the dim - 1 S branches and
/// (lambda / mu + 2) |s|^2 on the P branch, at k = 2 pi m / N.
template <int dim>
std::vector<double>
periodic_lattice_spectrum(const unsigned int N, const double h, const bool corrected)
{
  return periodic_lattice_spectrum<dim>(N, [&](const dealii::Tensor<1, dim>& k) {
    const double s2 = lattice_symbol<dim>(k, h, corrected).norm_square();
    return std::make_pair(s2, (lame_ratio + 2) * s2);
  });
}

template <int dim>
void expect_periodic_spectrum_is_the_lattice_symbol(const unsigned int n)
{
  const Domain<dim> torus = []() {
    std::array<double, dim> lengths;
    lengths.fill(1.0);
    return elastic_box<dim>(lengths, std::vector<BC>(2 * dim, BC::periodic));
  }();
  const double h = 1.3, dx = 1.0 / (n - 1);
  struct Case
  {
    std::string kind;
    std::string form;
    bool corrected;
  };
  for (const Case& configuration :
       {Case{"sph-classical", "nested", false}, Case{"sph-classical", "nested-difference", false},
        Case{"cspm", "nested", true}})
  {
    // The difference form's dense nonsymmetric solve is the costly one in 3D; its 2D case
    // covers the same code.
    if (dim == 3 && configuration.form == "nested-difference")
      continue;
    const auto method =
        create_method<dim>(configuration.kind, {{"Number of particles", std::to_string(n)},
                                                {"Smoothing length ratio", "1.3"},
                                                {"Elastic form", configuration.form}});
    const std::vector<double> computed = sorted_eigenvalues(*method, torus);
    std::vector<double> expected =
        periodic_lattice_spectrum<dim>(n - 1, h, configuration.corrected);
    for (double& lambda : expected)
      lambda /= dx * dx;
    ASSERT_EQ(computed.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back())
          << configuration.kind << " " << configuration.form << ", eigenvalue " << i;

    // The zero-energy modes: the translations (k = 0) and every branch of the checkerboard
    // family, s(k) = 0 wherever each k_d dx is 0 or pi, 2^d - 1 wave vectors.
    const auto n_zero = std::count_if(computed.begin(), computed.end(), [&](const double lambda) {
      return std::abs(lambda) < 1e-10 * computed.back();
    });
    EXPECT_EQ(n_zero, dim + dim * ((1 << dim) - 1)) << configuration.kind;
  }
}

// Formulas section 13: on a periodic lattice both steps of the nested forms are i s(k), so
// that the spectrum is mu |s|^2 on the S branches and (lambda + 2 mu) |s|^2 on the P branch,
// with s divided by L_i = 1.0105 for Bonet and Lok's corrected gradient; the sum form and the
// difference form agree there. The checkerboard modes cost no energy, corrected or not.
TEST(ParticleElasticity, PeriodicSpectrumIsTheLatticeSymbol)
{
  expect_periodic_spectrum_is_the_lattice_symbol<2>(13);
  expect_periodic_spectrum_is_the_lattice_symbol<3>(7);
}

// The non-nested form on the periodic lattice: the S branches are Brookshaw's Laplacian
// symbol, the P branch that plus (lambda / mu + 1) |s|^2 of the nested grad div. Neither
// vanishes at the checkerboard: only the translations have zero energy, and the P branch
// there is carried by the shear Laplacian alone.
TEST(ParticleElasticity, NonNestedShearHasNoCheckerboardMode)
{
  const unsigned int n = 13;
  Domain<2> torus = elastic_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::periodic));
  const auto method = create_method<2>("sph-brookshaw", {{"Number of particles", std::to_string(n)},
                                                         {"Smoothing length ratio", "1.3"},
                                                         {"Elastic form", "non-nested"}});
  const std::vector<double> computed = sorted_eigenvalues(*method, torus);
  const double dx = 1.0 / (n - 1);
  std::vector<double> expected =
      periodic_lattice_spectrum<2>(n - 1, [](const dealii::Tensor<1, 2>& k) {
        const double shear = brookshaw_symbol<2>(k, 1.3);
        return std::make_pair(shear, shear + (lame_ratio + 1) *
                                                 lattice_symbol<2>(k, 1.3, false).norm_square());
      });
  for (double& lambda : expected)
    lambda /= dx * dx;
  ASSERT_EQ(computed.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back()) << i;
  const auto n_zero = std::count_if(computed.begin(), computed.end(), [&](const double lambda) {
    return std::abs(lambda) < 1e-10 * computed.back();
  });
  EXPECT_EQ(n_zero, 2);
}

/// The Hessian rows of the particle at the centre of a lattice of spacing 1 wide enough for its
/// whole neighbourhood, assembled by the scalar operators of `kind` (fpm or the third-order
/// mfpm-corrected) alone: each neighbour's offset and its coefficient per second derivative.
template <int dim>
std::vector<std::pair<dealii::Tensor<1, dim>, std::vector<double>>>
centre_hessian_rows(const std::string& kind, const double h)
{
  const auto kernel = create_kernel("cubic-spline", dim);
  const unsigned int n =
      2 * static_cast<unsigned int>(std::ceil(kernel->support_factor() * 3.0)) + 1;
  std::array<double, dim> edges;
  edges.fill(n - 1.0);
  ParticleSet<dim> lattice = ParticleSet<dim>::lattice(edges, n, false);
  unsigned int centre = 0;
  for (unsigned int i = 0; i < lattice.size(); ++i)
  {
    bool middle = true;
    for (unsigned int d = 0; d < dim; ++d)
      middle = middle && lattice.position[i][d] == (n - 1) / 2;
    if (middle)
      centre = i;
  }
  // The corners' moment systems need more neighbours than h = 1.3 gives them; only the centre's
  // row is taken.
  lattice.set_smoothing_lengths(3.0);
  lattice.smoothing_length[centre] = h;
  const ParticleOperators<dim> ops = kind == "fpm"
                                         ? fpm_operators<dim>(lattice, *kernel, true)
                                         : third_order_mfpm_operators<dim>(lattice, *kernel, true);
  std::vector<std::pair<dealii::Tensor<1, dim>, std::vector<double>>> rows;
  for (auto entry = ops.hessian[0].begin(centre); entry != ops.hessian[0].end(centre); ++entry)
  {
    std::vector<double> coefficients;
    for (const auto& second_derivative : ops.hessian)
      coefficients.push_back(second_derivative.el(centre, entry->column()));
    rows.emplace_back(lattice.position[entry->column()] - lattice.position[centre], coefficients);
  }
  return rows;
}

/// The direct form's plane-wave matrix per unit mu on the lattice of spacing 1, from the scalar
/// Hessian rows: a plane wave u = a e^(i k . x) has the Hessian -H(k) u with H_jl(k) = -sum_r
/// c_jl(r) e^(i k . r), so that C : hess u is -(tr(H) I + (lambda / mu + 1) H) u.
template <int dim>
Eigen::MatrixXd
direct_symbol(const dealii::Tensor<1, dim>& k,
              const std::vector<std::pair<dealii::Tensor<1, dim>, std::vector<double>>>& rows)
{
  // The position of d^2 / dx_j dx_l among the second derivatives: xx, yy, zz, xy, xz, yz.
  const unsigned int position[3][3] = {
      {0, dim == 2 ? 2u : 3u, 4}, {dim == 2 ? 2u : 3u, 1, 5}, {4, 5, 2}};
  Eigen::MatrixXcd hessian = Eigen::MatrixXcd::Zero(dim, dim);
  for (const auto& [r, coefficients] : rows)
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int l = 0; l < dim; ++l)
        hessian(j, l) -= coefficients[position[j][l]] * std::exp(std::complex<double>(0, k * r));
  // The rows are even in r on a lattice: the symbol is real.
  EXPECT_LT(hessian.imag().norm(), 1e-12 * (1 + hessian.real().norm()));
  return hessian.trace().real() * Eigen::MatrixXd::Identity(dim, dim) +
         (lame_ratio + 1) * hessian.real();
}

/// Formulas section 14: the direct form on a periodic lattice, whose spectrum is the eigenvalues
/// of direct_symbol() over the lattice's wave vectors. Nothing but the translations costs no
/// energy: no checkerboard.
template <int dim>
void expect_direct_form_on_the_periodic_lattice(const std::string& kind, const unsigned int n)
{
  std::array<double, dim> lengths;
  lengths.fill(1.0);
  const Domain<dim> torus = elastic_box<dim>(lengths, std::vector<BC>(2 * dim, BC::periodic));
  const double dx = 1.0 / (n - 1);
  const auto method = create_method<dim>(kind, {{"Number of particles", std::to_string(n)},
                                                {"Smoothing length ratio", "1.3"},
                                                {"Elastic form", "direct"}});
  const std::vector<double> computed = sorted_eigenvalues(*method, torus);

  const auto rows = centre_hessian_rows<dim>(kind, 1.3);
  std::vector<double> expected;
  for_each_periodic_wave<dim>(n - 1, [&](const dealii::Tensor<1, dim>& k) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> branches(direct_symbol<dim>(k, rows));
    for (unsigned int b = 0; b < dim; ++b)
      expected.push_back(branches.eigenvalues()[b] / (dx * dx));
  });
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(computed.size(), expected.size()) << kind;
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back()) << kind << ", eigenvalue " << i;
  const auto n_zero = std::count_if(computed.begin(), computed.end(), [&](const double lambda) {
    return std::abs(lambda) < 1e-8 * computed.back();
  });
  EXPECT_EQ(n_zero, dim) << kind;
}

TEST(ParticleElasticity, DirectFormOnThePeriodicLatticeIsCOfTheScalarHessianSymbol)
{
  expect_direct_form_on_the_periodic_lattice<2>("fpm", 13);
  expect_direct_form_on_the_periodic_lattice<2>("mfpm-corrected", 13);
  expect_direct_form_on_the_periodic_lattice<3>("fpm", 7);
}

/// Ganzenmueller's linearised penalty on a plane wave of the lattice of spacing 1, over mu and
/// the mass: (alpha E / mu) sum_r W(r) / |r|^2 r^ r^T [(1 - cos k . r) - (s . r) sin(k . r) / 2],
/// from e_ab = u_a - u_b - (H_a + H_b) X_ab / 2 with H = i a s^T.
dealii::Tensor<2, 2> hourglass_symbol(const dealii::Tensor<1, 2>& k,
                                      const dealii::Tensor<1, 2>& s,
                                      const double alpha_E_over_mu,
                                      const double h)
{
  const auto kernel = create_kernel("cubic-spline", 2);
  const int reach = std::ceil(kernel->support_factor() * h);
  dealii::Tensor<2, 2> symbol;
  for (int x = -reach; x <= reach; ++x)
    for (int y = -reach; y <= reach; ++y)
    {
      const dealii::Tensor<1, 2> r({double(x), double(y)});
      const double distance = r.norm();
      if (distance == 0.0)
        continue;
      const dealii::Tensor<1, 2> unit = r / distance;
      symbol += alpha_E_over_mu * kernel->value(distance, h) / (distance * distance) *
                ((1 - std::cos(k * r)) - 0.5 * (s * r) * std::sin(k * r)) *
                dealii::outer_product(unit, unit);
    }
  return symbol;
}

/// The eigenvalues of the roller square of N spacings of 1 for a form whose plane-wave matrix
/// is symbol(k), k = pi (m, n) / N, as below.
template <typename Symbol>
std::vector<double> roller_square_spectrum_of_symbol(const unsigned int N, const Symbol& symbol)
{
  std::vector<double> values;
  for (unsigned int m = 0; m <= N; ++m)
    for (unsigned int n = 0; n <= N; ++n)
    {
      const Eigen::Matrix2d M = symbol(dealii::Tensor<1, 2>({pi * m / N, pi * n / N}));
      const double M00 = M(0, 0), M11 = M(1, 1), M01 = M(0, 1);
      const bool x_moves = m > 0 && m<N, y_moves = n> 0 && n < N;
      if (x_moves && y_moves)
      {
        const double mean = (M00 + M11) / 2, radius = std::hypot((M00 - M11) / 2, M01);
        values.push_back(mean - radius);
        values.push_back(mean + radius);
      }
      else if (x_moves)
        values.push_back(M00);
      else if (y_moves)
        values.push_back(M11);
    }
  std::sort(values.begin(), values.end());
  return values;
}

/// The eigenvalues (omega / c_S)^2 of the roller square of N spacings of 1 under a form whose
/// plane-wave matrix is M(k) = shear(k) I + (lambda / mu + 1) s(k) s(k)^T: the reflections
/// across the rollers make it a cell of a periodic lattice of period 2N, whose symmetric modes
/// are u_a = b_a sin(k_a x_a) prod_{d != a} cos(k_d x_d), k = pi (m, n) / N. Component a needs
/// 0 < m_a < N (its sine vanishes at the lattice points otherwise): where both indices are
/// inside, both eigenvalues of M; where one is 0 or N, M_aa of the component that moves.
template <typename Shear>
std::vector<double> roller_square_spectrum(const unsigned int N,
                                           const Shear& shear,
                                           const double h,
                                           const double alpha_E_over_mu = 0.0)
{
  return roller_square_spectrum_of_symbol(N, [&](const dealii::Tensor<1, 2>& k) {
    const dealii::Tensor<1, 2> s = lattice_symbol<2>(k, h, false);
    const double c = lame_ratio + 1, diagonal = shear(k);
    const dealii::Tensor<2, 2> penalty = hourglass_symbol(k, s, alpha_E_over_mu, h);
    Eigen::Matrix2d M;
    M(0, 0) = diagonal + c * s[0] * s[0] + penalty[0][0];
    M(1, 1) = diagonal + c * s[1] * s[1] + penalty[1][1];
    M(0, 1) = M(1, 0) = c * s[0] * s[1] + penalty[0][1];
    return M;
  });
}

// On the roller square with mirror ghosts every particle sees a complete lattice and the
// spectrum is the lattice symbol at the roller box's wave vectors, for the nested forms (sum
// and difference, and with hourglass control), the non-nested one and the direct one, the free
// surfaces' and fixed faces' errors absent.
TEST(ParticleElasticity, MirroredRollerSquareIsTheLatticeSymbol)
{
  const unsigned int N = 12;
  const Domain<2> square = elastic_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::roller));
  const auto nested_shear = [](const dealii::Tensor<1, 2>& k) {
    return lattice_symbol<2>(k, 1.3, false).norm_square();
  };
  const auto brookshaw_shear = [](const dealii::Tensor<1, 2>& k) {
    return brookshaw_symbol<2>(k, 1.3);
  };
  const std::vector<double> nested = roller_square_spectrum(N, nested_shear, 1.3),
                            non_nested = roller_square_spectrum(N, brookshaw_shear, 1.3),
                            controlled = roller_square_spectrum(N, nested_shear, 1.3, 0.5 * 2.6);
  ASSERT_EQ(nested.size(), 2 * (N - 1) * (N - 1) + 4 * (N - 1));
  using Case = std::tuple<std::string, std::string, std::string>;
  for (const auto& [kind, form, alpha] :
       {Case{"sph-classical", "nested", "0"}, Case{"sph-classical", "nested-difference", "0"},
        Case{"sph-brookshaw", "non-nested", "0"}, Case{"sph-classical", "nested", "0.5"}})
  {
    const auto method = create_method<2>(kind, {{"Number of particles", std::to_string(N + 1)},
                                                {"Smoothing length ratio", "1.3"},
                                                {"Boundary treatment", "mirror"},
                                                {"Elastic form", form},
                                                {"Hourglass control", alpha}});
    const std::vector<double> computed = sorted_eigenvalues(*method, square);
    const std::vector<double>& expected =
        form == "non-nested" ? non_nested : (alpha == "0" ? nested : controlled);
    ASSERT_EQ(computed.size(), expected.size()) << form;
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_NEAR(computed[i], expected[i] * N * N, 1e-10 * expected.back() * N * N)
          << form << ", eigenvalue " << i;
  }

  // The direct form on FPM's Hessian: the same cell of the reflected lattice.
  const auto rows = centre_hessian_rows<2>("fpm", 1.3);
  const std::vector<double> direct = roller_square_spectrum_of_symbol(
      N, [&](const dealii::Tensor<1, 2>& k) { return Eigen::Matrix2d(direct_symbol<2>(k, rows)); });
  const auto method = create_method<2>("fpm", {{"Number of particles", std::to_string(N + 1)},
                                               {"Smoothing length ratio", "1.3"},
                                               {"Boundary treatment", "mirror"},
                                               {"Elastic form", "direct"}});
  const std::vector<double> computed = sorted_eigenvalues(*method, square);
  ASSERT_EQ(computed.size(), direct.size());
  for (std::size_t i = 0; i < direct.size(); ++i)
    ASSERT_NEAR(computed[i], direct[i] * N * N, 1e-10 * direct.back() * N * N)
        << "direct, eigenvalue " << i;
}

// Hourglass control on the periodic lattice: each wave vector's 2 x 2 matrix is the nested
// form's mu |s|^2 I + (lambda + mu) s s^T plus the penalty's symbol, which vanishes for long
// waves (the pair error of a linear field is zero) and is positive at the checkerboard, so that
// only the translations keep zero energy. For the sum form and the difference form, classical
// and corrected.
TEST(ParticleElasticity, HourglassControlOnThePeriodicLatticeIsItsSymbol)
{
  const unsigned int n = 13, N = n - 1;
  const double alpha = 0.5, h = 1.3, E_over_mu = 2 * 1.3;
  const Domain<2> torus = elastic_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::periodic));
  for (const auto& [kind, form] : std::vector<std::pair<std::string, std::string>>{
           {"sph-classical", "nested"}, {"sph-classical", "nested-difference"}, {"cspm", "nested"}})
  {
    const auto method = create_method<2>(kind, {{"Number of particles", std::to_string(n)},
                                                {"Smoothing length ratio", "1.3"},
                                                {"Elastic form", form},
                                                {"Hourglass control", "0.5"}});
    const std::vector<double> computed = sorted_eigenvalues(*method, torus);
    std::vector<double> expected;
    for (unsigned int m = 0; m < N; ++m)
      for (unsigned int l = 0; l < N; ++l)
      {
        const dealii::Tensor<1, 2> k({2 * pi * m / N, 2 * pi * l / N});
        const dealii::Tensor<1, 2> s = lattice_symbol<2>(k, h, kind == "cspm");
        const dealii::Tensor<2, 2> M = s.norm_square() * dealii::unit_symmetric_tensor<2>() +
                                       (lame_ratio + 1) * dealii::outer_product(s, s) +
                                       hourglass_symbol(k, s, alpha * E_over_mu, h);
        const double mean = (M[0][0] + M[1][1]) / 2,
                     radius = std::hypot((M[0][0] - M[1][1]) / 2, M[0][1]);
        expected.push_back((mean - radius) * N * N);
        expected.push_back((mean + radius) * N * N);
      }
    std::sort(expected.begin(), expected.end());
    ASSERT_EQ(computed.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back())
          << kind << " " << form << " " << i;
    const auto n_zero = std::count_if(computed.begin(), computed.end(), [&](const double lambda) {
      return std::abs(lambda) < 1e-10 * computed.back();
    });
    EXPECT_EQ(n_zero, 2) << kind << " " << form;
  }
  // Long waves: the penalty's symbol vanishes at second order in k with the corrected
  // gradient, whose s is k to second order.
  const dealii::Tensor<1, 2> k({1e-3, 0.0});
  EXPECT_LT(hourglass_symbol(k, lattice_symbol<2>(k, h, true), 1.0, h).norm(), 1e-9);
}

// The strain a transient run draws, du_x/dx at every particle (those on the faces included),
// of the roller square's P mode u = (sin(pi x), 0): with the odd ghosts across x = 0 and 1 the
// gradient is G sin(k x) = s_x(k) cos(k x) exactly, s the lattice symbol at k dx = pi / N.
TEST(ParticleElasticity, StrainOfARollerModeIsTheSymbolTimesItsDerivative)
{
  const unsigned int N = 12;
  const Domain<2> square = elastic_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::roller));
  const auto method =
      create_method<2>("sph-classical", {{"Number of particles", std::to_string(N + 1)},
                                         {"Smoothing length ratio", "1.3"},
                                         {"Boundary treatment", "mirror"}});
  const DiscreteProblem<2> problem = method->eigenproblem(square, N, true);
  dealii::Vector<double> u(problem.size()), strain(problem.strain_points.size());
  for (unsigned int i = 0; i < problem.size(); ++i)
    u[i] = problem.component(i) == 0 ? std::sin(pi * problem.coordinates[i][0]) : 0.0;
  problem.strain.vmult(strain, u);
  const double s_x = lattice_symbol<2>(dealii::Tensor<1, 2>({pi / N, 0.0}), 1.3, false)[0] * N;
  ASSERT_EQ(strain.size(), (N + 1) * (N + 1));
  for (unsigned int p = 0; p < strain.size(); ++p)
    EXPECT_NEAR(strain[p], s_x * std::cos(pi * problem.strain_points[p][0]), 1e-12 * s_x) << p;
}

// The symbol itself against an independent computation (formulas section 13): cubic spline,
// h = 1.3 dx, along an axis, omega_h / omega = |s| / |k| = 0.983, 0.852, 0.504, 0.191, 0 at
// k dx / pi = 0.1, 0.25, 0.5, 0.75, 1, and L_i = 1.0105.
TEST(ParticleElasticity, LatticeSymbolAlongAnAxis)
{
  const std::vector<std::pair<double, double>> ratios = {
      {0.1, 0.983}, {0.25, 0.852}, {0.5, 0.504}, {0.75, 0.191}, {1.0, 0.0}};
  for (const auto& [k_dx, ratio] : ratios)
  {
    const dealii::Tensor<1, 2> k({k_dx * pi, 0.0});
    EXPECT_NEAR(lattice_symbol<2>(k, 1.3, false).norm() / k.norm(), ratio, 5e-4) << k_dx;
  }
  const dealii::Tensor<1, 2> k({0.1, 0.0});
  EXPECT_NEAR(lattice_symbol<2>(k, 1.3, false).norm() / lattice_symbol<2>(k, 1.3, true).norm(),
              1.0105, 5e-5);
}

/// How many of `lambda` (increasing) are zero (below 1e-10 of the largest in magnitude), soft
/// (below 1e-3 of it) and below `lowest_exact`, and the smallest.
struct SpectrumCounts
{
  int zero = 0, soft = 0, below_lowest_exact = 0;
  double smallest = 0.0;
};
SpectrumCounts count(const std::vector<double>& lambda, const double lowest_exact)
{
  SpectrumCounts counts;
  const double largest = std::max(std::abs(lambda.front()), std::abs(lambda.back()));
  for (const double l : lambda)
  {
    counts.zero += std::abs(l) < 1e-10 * largest;
    counts.soft += l < 1e-3 * largest;
    counts.below_lowest_exact += l < lowest_exact;
  }
  counts.smallest = lambda.front() / largest;
  return counts;
}

// The roller box of 12 x 9 spacings, h = 1.3 dx, the normal components on the faces eliminated
// and the rest mirrored: an independent computation of the classical nested form with the
// ghosts' stresses mirrored (the difference form) found 214 unknowns, no zero eigenvalue, 11
// below 1e-3 of the largest and 97 below the lowest physical one, S(1,1), pi^2 (1 + 1 / 0.75^2):
// short waves that cost almost no energy. The sum form (the varied strain energy) is positive
// semi-definite on every set, the truncated one included, which the difference form is not.
// The count 11 is also what this form gives: the sum form of the varied energy (with 2^-m of
// the energy and the mass of a particle on m mirror faces) on the mirrored lattice.
TEST(ParticleElasticity, RollerBoxHasSoftShortWavesAndNoZeroMode)
{
  const Domain<2> box = elastic_box<2>({{1.0, 0.75}}, std::vector<BC>(4, BC::roller));
  const double lowest_exact = pi * pi * (1 + 1 / 0.5625);
  const auto method = [](const std::string& form, const std::string& treatment) {
    return create_method<2>("sph-classical", {{"Number of particles", "13"},
                                              {"Smoothing length ratio", "1.3"},
                                              {"Elastic form", form},
                                              {"Boundary treatment", treatment}});
  };
  const std::vector<double> mirrored =
      sorted_eigenvalues(*method("nested-difference", "mirror"), box);
  ASSERT_EQ(mirrored.size(), 214u);
  const SpectrumCounts counts = count(mirrored, lowest_exact);
  EXPECT_EQ(counts.zero, 0);
  EXPECT_EQ(counts.soft, 11);
  EXPECT_EQ(counts.below_lowest_exact, 97);

  // With mirror ghosts across rollers every neighbourhood is complete and the body is one cell
  // of its reflections, which are symmetries of the solid: the sum form is the difference form.
  // (Across a fixed face the ghosts are odd in every component, which no reflection of an
  // isotropic solid is, and the two forms differ.)
  const std::vector<double> sum_form = sorted_eigenvalues(*method("nested", "mirror"), box);
  ASSERT_EQ(sum_form.size(), mirrored.size());
  for (std::size_t i = 0; i < mirrored.size(); ++i)
    ASSERT_NEAR(sum_form[i], mirrored[i], 1e-10 * mirrored.back()) << i;

  for (const std::string treatment : {"mirror", "truncated"})
  {
    const SpectrumCounts sum_form =
        count(sorted_eigenvalues(*method("nested", treatment), box), lowest_exact);
    EXPECT_GT(sum_form.smallest, 0.0) << treatment;
    EXPECT_EQ(sum_form.zero, 0) << treatment;
  }
  EXPECT_LT(count(sorted_eigenvalues(*method("nested-difference", "truncated"), box), lowest_exact)
                .smallest,
            0.0);
}

// The sum form is the varied strain energy sum_p V_p eps_p^T C eps_p on any set: on perturbed
// particles its matrix is symmetric bit for bit, and with every face free the two translations
// (whose difference-form strain is zero) cost no energy; with a fixed face none is free.
TEST(ParticleElasticity, NestedSumFormIsTheStrainEnergyOnPerturbedParticles)
{
  for (const BC left : {BC::free, BC::fixed})
  {
    std::vector<BC> faces(4, BC::free);
    faces[0] = left;
    const Domain<2> box = elastic_box<2>({{1.0, 0.75}}, faces);
    const auto method = create_method<2>("sph-classical", {{"Number of particles", "11"},
                                                           {"Particle distribution", "perturbed"},
                                                           {"Elastic form", "nested"}});
    method->check(box);
    const DiscreteProblem<2> problem = method->eigenproblem(box, method->resolution(box));
    ASSERT_TRUE(problem.symmetric);
    const unsigned int n = problem.size();
    double largest = 0.0;
    for (unsigned int i = 0; i < n; ++i)
      for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
      {
        ASSERT_EQ(entry->value(), problem.A.el(entry->column(), i))
            << "(" << i << ", " << entry->column() << ")";
        largest = std::max(largest, std::abs(entry->value()));
      }
    std::vector<double> eigenvalues;
    for (const auto& lambda : compute_all_eigenvalues(problem))
      eigenvalues.push_back(lambda.real());
    std::sort(eigenvalues.begin(), eigenvalues.end());
    EXPECT_GT(eigenvalues.front(), -1e-12 * eigenvalues.back()) << "left face " << int(left);
    for (unsigned int c = 0; c < 2; ++c)
    {
      dealii::Vector<double> translation(n), force(n);
      for (unsigned int i = 0; i < n; ++i)
        translation[i] = problem.component(i) == c ? 1.0 : 0.0;
      problem.A.vmult(force, translation);
      if (left == BC::free)
        EXPECT_LT(force.linfty_norm(), 1e-13 * largest) << "component " << c;
      else
        EXPECT_GT(force.linfty_norm(), 1e-3 * largest) << "component " << c;
    }
  }
}

// What the particle kinds cannot do with a displacement is refused with the entry or the part
// it concerns: a roller on a curved part, whose normal is no coordinate, and the static
// problem, which they have for the scalar field only.
TEST(ParticleElasticity, RefusesWhatItCannotDo)
{
  Domain<2> disc;
  disc.shape = Shape::ball;
  disc.conditions = {BC::roller};
  disc.equation = make_elasticity<2>(1.0, 0.3, PlaneState::strain);
  const auto method = create_method<2>("sph-classical", {{"Mesh resolution", "2"}});
  try
  {
    method->check(disc);
    ADD_FAILURE() << "a roller on the disc's circle was taken";
  }
  catch (const InputError& error)
  {
    EXPECT_NE(std::string(error.what()).find("is a roller"), std::string::npos) << error.what();
  }
  const Domain<2> square = elastic_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::fixed));
  EXPECT_THROW(method->static_system(square, StaticProblem<2>(2), 4), InputError);
  // Hourglass control on a form without zero-energy modes, or on a scalar field.
  const auto controlled_non_nested = create_method<2>(
      "sph-brookshaw", {{"Elastic form", "non-nested"}, {"Hourglass control", "0.1"}});
  EXPECT_THROW(controlled_non_nested->check(square), InputError);
  const auto controlled = create_method<2>("sph-classical", {{"Hourglass control", "0.1"}});
  EXPECT_NO_THROW(controlled->check(square));
  EXPECT_THROW(controlled->check(Domain<2>()), InputError);
  EXPECT_THROW(create_method<2>("sph-classical", {{"Elastic form", "nested-difference"}})
                   ->check(Domain<2>()),
               InputError);
  // The Jaumann rate on a scalar field.
  EXPECT_THROW(create_method<2>("sph-classical", {{"Stress rate", "jaumann"}})->check(Domain<2>()),
               InputError);
  // The direct form on a kind without second derivatives, or with hourglass control.
  for (const std::string kind : {"sph-classical", "sph-brookshaw", "cspm"})
    try
    {
      create_method<2>(kind, {{"Elastic form", "direct"}})->check(square);
      ADD_FAILURE() << kind << " took the direct form";
    }
    catch (const InputError& error)
    {
      EXPECT_NE(std::string(error.what()).find("solves none"), std::string::npos) << error.what();
    }
  EXPECT_THROW(
      create_method<2>("rkpm", {{"Elastic form", "direct"}, {"Basis", "linear"}})->check(square),
      InputError);
  EXPECT_NO_THROW(create_method<2>("rkpm", {{"Elastic form", "direct"}})->check(square));
  EXPECT_THROW(create_method<2>("fpm", {{"Elastic form", "direct"}, {"Hourglass control", "0.1"}})
                   ->check(square),
               InputError);
}
} // namespace
} // namespace sphfem

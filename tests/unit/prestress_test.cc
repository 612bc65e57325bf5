#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/method.h>
#include <sphfem/equations/elasticity_equation.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/studies/bloch_symbol.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/tensor.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "lattice_offsets.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

// Elastic particles linearised about a uniform pre-stress sigma_0 (formulas section 14): the
// assembled operators against plane-wave symbols derived by hand, Swegle's relation in 1D, the
// updated-Lagrangian rows against a finite-difference Jacobian of the nonlinear momentum
// equation, and the limit of long waves against the pre-stressed continuum.
namespace sphfem
{
namespace
{
using BC = BoundaryCondition;
const double pi = dealii::numbers::PI;

/// An elastic body with E, nu and the pre-stress `stress` (absolute), unchecked: the tests
/// take states that a parameter file would refuse as no equilibrium.
template <int dim>
Domain<dim> prestressed_box(const std::array<double, dim>& lengths,
                            const std::vector<BC>& faces,
                            const double youngs_modulus,
                            const double poissons_ratio,
                            const std::array<std::array<double, 3>, 3>& stress)
{
  auto equation = std::make_shared<ElasticityEquation<dim>>();
  equation->set_material(youngs_modulus, poissons_ratio, PlaneState::strain);
  equation->set_prestress(stress);
  Domain<dim> domain;
  domain.edge_lengths = lengths;
  domain.conditions = faces;
  domain.equation = equation;
  return domain;
}

/// Every eigenvalue's real part, increasing, and the largest imaginary part.
template <int dim>
std::vector<double> sorted_eigenvalues(const Method<dim>& method,
                                       const Domain<dim>& domain,
                                       double* largest_imaginary = nullptr)
{
  std::vector<double> values;
  double imaginary = 0.0;
  for (const auto& lambda :
       compute_all_eigenvalues(method.eigenproblem(domain, method.resolution(domain))))
  {
    values.push_back(lambda.real());
    imaginary = std::max(imaginary, std::abs(lambda.imag()));
  }
  if (largest_imaginary)
    *largest_imaginary = imaginary;
  std::sort(values.begin(), values.end());
  return values;
}

/// The lattice sums of spacing 1 (V_j = 1) at wave vector k: s(k) = -sum_j sin(k . r_j)
/// grad W(r_j) (G u = i s u for u = e^(i k . x)), Q(k) = sum_j (1 - cos(k . r_j)) H(r_j), H the
/// Hessian of W, and A(k), by the kernel's radial derivatives alone.
template <int dim>
struct LatticeSums
{
  Eigen::VectorXd s = Eigen::VectorXd::Zero(dim);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(dim, dim);
  /// Monaghan's artificial stress with n = 4, f = W(r) / W(dx): the same sum of the variation of
  /// f^4 grad W, f^4 H + 4 f^3 grad W grad W^T / W(dx).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(dim, dim);
};

template <int dim>
LatticeSums<dim>
lattice_sums(const dealii::Tensor<1, dim>& k, const std::string& kernel_name, const double h)
{
  const auto kernel = create_kernel(kernel_name, dim);
  const int reach = std::ceil(kernel->support_factor() * h);
  LatticeSums<dim> sums;
  const double reference = kernel->value(1.0, h);
  for_each_lattice_offset<dim>(reach, [&](const dealii::Tensor<1, dim>& r, const double distance) {
    const double first = kernel->first_derivative(distance, h);
    const double second = kernel->second_derivative(distance, h);
    const double f = kernel->value(distance, h) / reference;
    for (int a = 0; a < dim; ++a)
    {
      sums.s[a] -= std::sin(k * r) * first * r[a] / distance;
      for (int b = 0; b < dim; ++b)
      {
        const double hessian = (second - first / distance) * r[a] * r[b] / (distance * distance) +
                               (a == b ? first / distance : 0.0);
        sums.Q(a, b) += (1 - std::cos(k * r)) * hessian;
        sums.A(a, b) += (1 - std::cos(k * r)) *
                        (std::pow(f, 4) * hessian + 4 * std::pow(f, 3) / reference * first * first *
                                                        r[a] * r[b] / (distance * distance));
      }
    }
  });
  return sums;
}

/// C(s) a = [C : sym(a s^T)] s over mu, as a matrix on a, for lambda / mu = `ratio`:
/// (|s|^2 I + (ratio + 1) s s^T).
Eigen::MatrixXd elastic_part(const Eigen::VectorXd& s, const double ratio)
{
  const Eigen::Index dim = s.size();
  return s.squaredNorm() * Eigen::MatrixXd::Identity(dim, dim) + (ratio + 1) * s * s.transpose();
}

/// The plane-wave matrices over mu, with sigma = sigma_0 / mu (formulas section 14):
/// total Lagrangian, C(s) + (s . sigma . s) I; updated Lagrangian, that plus 2 (sigma s) s^T -
/// 2 sigma Q, from the kernel's motion and the density's.
Eigen::MatrixXd
total_lagrangian_symbol(const Eigen::VectorXd& s, const Eigen::MatrixXd& sigma, const double ratio)
{
  return elastic_part(s, ratio) + s.dot(sigma * s) * Eigen::MatrixXd::Identity(s.size(), s.size());
}

Eigen::MatrixXd updated_lagrangian_symbol(const Eigen::VectorXd& s,
                                          const Eigen::MatrixXd& Q,
                                          const Eigen::MatrixXd& sigma,
                                          const double ratio)
{
  return total_lagrangian_symbol(s, sigma, ratio) + 2 * (sigma * s) * s.transpose() - 2 * sigma * Q;
}

/// What the Jaumann rate changes in the updated-Lagrangian plane-wave matrix: its stress
/// increment lacks D sigma + sigma D - tr(D) sigma, D = sym(G) = i sym(a s^T), of the Truesdell
/// one, whose divergence i (.) s adds -(1/2) [(s . sigma . s) I + s s^T sigma + |s|^2 sigma] +
/// (1/2) sigma s s^T.
Eigen::MatrixXd jaumann_correction(const Eigen::VectorXd& s, const Eigen::MatrixXd& sigma)
{
  const Eigen::Index dim = s.size();
  return -0.5 * (s.dot(sigma * s) * Eigen::MatrixXd::Identity(dim, dim) +
                 s * s.transpose() * sigma + s.squaredNorm() * sigma) +
         0.5 * sigma * s * s.transpose();
}

/// The eigenvalues of a periodic lattice of N^dim particles of spacing dx whose plane wave
/// e^(i k . x) has the matrix symbol(k) / dx^2, k dx = 2 pi m / N.
template <int dim, typename Symbol>
std::vector<double> periodic_spectrum(const unsigned int N, const double dx, const Symbol& symbol)
{
  std::vector<double> values;
  for_each_periodic_wave<dim>(N, [&](const dealii::Tensor<1, dim>& k) {
    const Eigen::VectorXcd lambda = Eigen::MatrixXd(symbol(k)).eigenvalues();
    for (Eigen::Index i = 0; i < lambda.size(); ++i)
      values.push_back(lambda[i].real() / (dx * dx));
  });
  std::sort(values.begin(), values.end());
  return values;
}

Eigen::MatrixXd
over_mu(const std::array<std::array<double, 3>, 3>& stress, const unsigned int dim, const double mu)
{
  Eigen::MatrixXd sigma(dim, dim);
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = 0; b < dim; ++b)
      sigma(a, b) = stress[a][b] / mu;
  return sigma;
}

// On a periodic lattice the pre-stressed nested forms are their plane-wave symbols at every
// wave vector: the total-Lagrangian one only adds the geometric stiffness (s . sigma_0 . s),
// with the classical gradient and with Bonet and Lok's corrected one; the updated-Lagrangian
// one adds the kernel's Hessian, which is what Swegle, Hicks and Attaway's analysis finds.
TEST(Prestress, PeriodicLatticeSpectrumIsTheSymbol)
{
  const unsigned int n = 13, N = n - 1;
  const double dx = 1.0 / N, h = 1.3, nu = 0.3;
  const double mu = 1 / (2 * (1 + nu)), ratio = 2 * nu / (1 - 2 * nu);
  for (const auto& stress :
       {std::array<std::array<double, 3>, 3>{{{{0.05, 0, 0}}, {{0, 0, 0}}}},
        std::array<std::array<double, 3>, 3>{{{{-0.02, 0.01, 0}}, {{0.01, -0.03, 0}}}},
        std::array<std::array<double, 3>, 3>{{{{0.03, 0.01, 0}}, {{0.01, -0.02, 0}}}}})
  {
    const Domain<2> torus =
        prestressed_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::periodic), 1.0, nu, stress);
    const Eigen::MatrixXd sigma = over_mu(stress, 2, mu);
    // Monaghan's R over mu: -epsilon times the tensile principal part of sigma_0 / mu.
    const double epsilon = 0.3;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> principal(sigma);
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2, 2);
    for (int a = 0; a < 2; ++a)
      R -= epsilon * std::max(principal.eigenvalues()[a], 0.0) * principal.eigenvectors().col(a) *
           principal.eigenvectors().col(a).transpose();
    struct Case
    {
      std::string kind, form;
      double artificial_stress;
      std::string rate = "truesdell";
    };
    for (const Case& configuration :
         {Case{"sph-classical", "total", 0}, Case{"cspm", "total", 0},
          Case{"sph-classical", "updated", 0}, Case{"sph-classical", "updated", epsilon},
          Case{"sph-classical", "updated", 0, "jaumann"}})
    {
      const auto method = create_method<2>(
          configuration.kind,
          {{"Number of particles", std::to_string(n)},
           {"Smoothing length ratio", "1.3"},
           {"Lagrangian form", configuration.form},
           {"Stress rate", configuration.rate},
           {"Artificial stress", std::to_string(configuration.artificial_stress)}});
      const std::vector<double> computed = sorted_eigenvalues(*method, torus);
      // Bonet and Lok's correction divides s by the lattice's moment L (a multiple of I).
      const double moment =
          configuration.kind == "cspm"
              ? lattice_sums<2>(dealii::Tensor<1, 2>({1e-6, 0}), "cubic-spline", h).s[0] / 1e-6
              : 1.0;
      const std::vector<double> expected =
          periodic_spectrum<2>(N, dx, [&](const dealii::Tensor<1, 2>& k) {
            const LatticeSums<2> sums = lattice_sums<2>(k, "cubic-spline", h);
            if (configuration.form == "total")
              return Eigen::MatrixXd(total_lagrangian_symbol(sums.s / moment, sigma, ratio));
            return Eigen::MatrixXd(updated_lagrangian_symbol(sums.s, sums.Q, sigma, ratio) -
                                   2 * configuration.artificial_stress / epsilon * R * sums.A +
                                   (configuration.rate == "jaumann"
                                        ? jaumann_correction(sums.s, sigma)
                                        : Eigen::MatrixXd::Zero(2, 2)));
          });
      ASSERT_EQ(computed.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i)
        ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back())
            << configuration.kind << " " << configuration.form << " "
            << configuration.artificial_stress << " " << configuration.rate << ", eigenvalue " << i
            << ", sigma_0 xx = " << stress[0][0];
    }
  }
}

// The same in 3D for the updated form, whose Hessian term has the most index bookkeeping: a
// general pre-stress, shear components included, on the periodic 6^3 lattice.
TEST(Prestress, PeriodicLatticeSpectrumIsTheSymbolIn3D)
{
  const unsigned int n = 7, N = n - 1;
  const double dx = 1.0 / N, h = 1.3, nu = 0.3;
  const double mu = 1 / (2 * (1 + nu)), ratio = 2 * nu / (1 - 2 * nu);
  const std::array<std::array<double, 3>, 3> stress{
      {{{0.02, 0.005, -0.004}}, {{0.005, -0.01, 0.003}}, {{-0.004, 0.003, 0.015}}}};
  const Domain<3> torus =
      prestressed_box<3>({{1.0, 1.0, 1.0}}, std::vector<BC>(6, BC::periodic), 1.0, nu, stress);
  const Eigen::MatrixXd sigma = over_mu(stress, 3, mu);
  const auto method = create_method<3>("sph-classical", {{"Number of particles", std::to_string(n)},
                                                         {"Smoothing length ratio", "1.3"},
                                                         {"Lagrangian form", "updated"}});
  const std::vector<double> computed = sorted_eigenvalues(*method, torus);
  const std::vector<double> expected =
      periodic_spectrum<3>(N, dx, [&](const dealii::Tensor<1, 3>& k) {
        const LatticeSums<3> sums = lattice_sums<3>(k, "cubic-spline", h);
        return updated_lagrangian_symbol(sums.s, sums.Q, sigma, ratio);
      });
  ASSERT_EQ(computed.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_NEAR(computed[i], expected[i], 1e-10 * expected.back()) << "eigenvalue " << i;
}

// The dispersion study's Bloch waves, taken from the assembled rows of one node, are the
// hand-derived symbol at wave vectors off the periodic box's grid, for the updated form under
// a general pre-stress (the most terms) and for the corrected total form.
TEST(Prestress, BlochWavesOfTheRowsAreTheSymbol)
{
  const double nu = 0.3, mu = 1 / (2 * (1 + nu)), ratio = 2 * nu / (1 - 2 * nu);
  const std::array<std::array<double, 3>, 3> stress{{{{0.03, 0.01, 0}}, {{0.01, -0.02, 0}}}};
  const Domain<2> box =
      prestressed_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::roller), 1.0, nu, stress);
  const Eigen::MatrixXd sigma = over_mu(stress, 2, mu);
  const std::vector<dealii::Tensor<1, 2>> k_dx = {dealii::Tensor<1, 2>({0.3, 0.7}),
                                                  dealii::Tensor<1, 2>({2.1, -0.4}),
                                                  dealii::Tensor<1, 2>({pi, pi})};
  for (const std::string form : {"updated", "total"})
  {
    const auto method = create_method<2>(form == "updated" ? "sph-classical" : "cspm",
                                         {{"Number of particles", "13"},
                                          {"Smoothing length ratio", "1.3"},
                                          {"Lagrangian form", form}});
    const BlochSymbol<2> symbol = elastic_bloch_symbol(*method, box, k_dx);
    const double moment =
        lattice_sums<2>(dealii::Tensor<1, 2>({1e-6, 0}), "cubic-spline", 1.3).s[0] / 1e-6;
    for (std::size_t j = 0; j < k_dx.size(); ++j)
    {
      const LatticeSums<2> sums = lattice_sums<2>(k_dx[j], "cubic-spline", 1.3);
      const Eigen::MatrixXd M = form == "updated"
                                    ? updated_lagrangian_symbol(sums.s, sums.Q, sigma, ratio)
                                    : total_lagrangian_symbol(sums.s / moment, sigma, ratio);
      std::vector<double> expected, computed;
      for (const auto& lambda : Eigen::MatrixXd(M).eigenvalues())
        expected.push_back(lambda.real());
      for (const BlochBranch& branch : symbol.branches[j])
        computed.push_back(branch.lambda.real() * symbol.spacing * symbol.spacing);
      std::sort(expected.begin(), expected.end());
      std::sort(computed.begin(), computed.end());
      for (unsigned int b = 0; b < 2; ++b)
        EXPECT_NEAR(computed[b], expected[b], 1e-10 * std::max(std::abs(expected.back()), 1.0))
            << form << " k dx = " << k_dx[j] << ", branch " << b;
    }
  }
}

// FESystem(FE_Q(2), 2) with the geometric stiffness converges to the pre-stressed roller
// square's closed form, the box modes shifted by (k . sigma_0 . k) / mu, at rate 2p = 4: an
// independent check of the exact spectrum's shift as well.
TEST(Prestress, FiniteElementsConvergeToThePrestressedRollerSquare)
{
  const std::array<std::array<double, 3>, 3> stress{{{{0.05, 0, 0}}, {{0, -0.03, 0}}}};
  const Domain<2> square =
      prestressed_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::roller), 1.0, 0.3, stress);
  const ExactSpectrum<2>& exact = square.exact_spectrum();
  std::vector<std::vector<double>> errors;
  for (const unsigned int n : {4u, 8u})
  {
    const auto method =
        create_method<2>("fem", {{"Degree", "2"}, {"Number of elements", std::to_string(n)}});
    const std::vector<double> computed = sorted_eigenvalues(*method, square);
    errors.emplace_back();
    for (unsigned int mode = 1; mode <= 6; ++mode)
      errors.back().push_back(computed[mode - 1] / std::pow(exact.wavenumber(mode), 2) - 1);
  }
  for (unsigned int mode = 0; mode < 6; ++mode)
  {
    EXPECT_GT(errors[1][mode], 0.0) << "conforming elements are stiffer, mode " << mode + 1;
    EXPECT_NEAR(std::log2(errors[0][mode] / errors[1][mode]), 4.0, 0.3) << "mode " << mode + 1;
  }
}

// Swegle, Hicks and Attaway's relation (JCP 116, 1995), rederived for the sum form
// sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2) W'_ij with the density of the continuity
// equation and a stress increment (E + y sigma_0) eps: omega^2 = (E / rho) S^2 - (sigma_0 /
// rho) (2 sum_j V_j W''(x_j) (1 - cos k x_j) - (2 + y) S^2), S = sum_j V_j W'(x_j) sin(k x_j).
// The Truesdell rate of the equation's continuum has y = 1 (the long waves go as (E +
// sigma_0) k^2, the pre-stressed bar); the quoted "- S^2" is y = -1, a law in the Kirchhoff
// stress. On the periodic bar of spacing dx every k = 2 pi m / (N dx) is one eigenvalue; the
// shortest wave, S = 0, is unstable where sigma_0 sum_{j odd} W''(j dx) > 0 whatever y is: in
// tension with the cubic spline at h = 1.3 dx, whose nearest neighbour sits at q = 0.77 where
// W'' > 0.
TEST(Prestress, SweglesRelationInOneDimension)
{
  const unsigned int n = 41, N = n - 1;
  const double dx = 1.0 / N, E = 1.0, mu = 0.5; // nu = 0: lambda = 0, E = 2 mu
  for (const std::string kernel_name : {"cubic-spline", "quintic-spline", "wendland-c2"})
    for (const double h : {1.3, 2.0})
      for (const double stress : {-0.01, 0.01})
      {
        const Domain<1> bar =
            prestressed_box<1>({{1.0}}, {BC::periodic, BC::periodic}, E, 0.0, {{{{stress, 0, 0}}}});
        const auto method =
            create_method<1>("sph-classical", {{"Number of particles", std::to_string(n)},
                                               {"Smoothing length ratio", std::to_string(h)},
                                               {"Kernel", kernel_name},
                                               {"Lagrangian form", "updated"}});
        const std::vector<double> computed = sorted_eigenvalues(*method, bar);

        const auto kernel = create_kernel(kernel_name, 1);
        const int reach = std::ceil(kernel->support_factor() * h);
        std::vector<double> expected;
        double odd_curvature = 0.0;
        for (unsigned int m = 0; m < N; ++m)
        {
          const double k = 2 * pi * m / N;
          double S = 0.0, curvature = 0.0;
          for (int j = -reach; j <= reach; ++j)
            if (j != 0)
            {
              const double x = j, r = std::abs(x);
              S += kernel->first_derivative(r, h) * (x > 0 ? 1 : -1) * std::sin(k * x);
              curvature += kernel->second_derivative(r, h) * (1 - std::cos(k * x));
            }
          const double omega2 =
              (E / mu) * S * S - (stress / mu) * (2 * curvature - 3 * S * S); // rho = 1
          expected.push_back(omega2 / (dx * dx));
        }
        for (int j = 1; j <= reach; j += 2)
          odd_curvature += kernel->second_derivative(j, h);
        std::sort(expected.begin(), expected.end());
        ASSERT_EQ(computed.size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i)
          ASSERT_NEAR(computed[i], expected[i], 1e-10 * std::abs(expected.back()))
              << kernel_name << " h = " << h << " sigma_0 = " << stress << ", eigenvalue " << i;
        // Swegle's criterion at the shortest wave, k dx = pi, where S = 0: omega^2 =
        // -(4 sigma_0 / rho) sum_{j odd} W''(j dx) V; other waves may go unstable too.
        const bool negative = computed.front() < -1e-10 * std::abs(computed.back());
        if (stress * odd_curvature > 0)
        {
          EXPECT_TRUE(negative) << kernel_name << " h = " << h << " sigma_0 = " << stress;
        }
        if (kernel_name == "cubic-spline" && h == 1.3)
        {
          EXPECT_EQ(negative, stress > 0) << "sigma_0 = " << stress;
        }
      }
  // The criterion's named case.
  const auto cubic = create_kernel("cubic-spline", 1);
  EXPECT_GT(cubic->second_derivative(1.0, 1.3), 0.0);
}

/// The nonlinear updated-Lagrangian momentum equation of Gray, Monaghan and Swift's sum form
/// on particles at X + u: a_i = sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2) grad_i W_ij
/// with the kernel at the current positions, the density of the continuity equation to first
/// order, rho_i = rho_0 (1 - tr G_i), and sigma = sigma_0 + C : eps + G sigma_0 + sigma_0 G^T
/// - tr(G) sigma_0, the Truesdell rate integrated over a small step, or with `jaumann`
/// sigma_0 + C : eps + W sigma_0 - sigma_0 W, W = (G - G^T) / 2; rho_0 = 1.
Eigen::VectorXd updated_lagrangian_accelerations(const ParticleSet<2>& set,
                                                 const Kernel& kernel,
                                                 const Eigen::VectorXd& u,
                                                 const Eigen::Matrix2d& sigma_0,
                                                 const double lambda,
                                                 const double mu,
                                                 const bool jaumann = false)
{
  const unsigned int n = set.size();
  std::vector<Eigen::Vector2d> x(n);
  for (unsigned int i = 0; i < n; ++i)
    x[i] = Eigen::Vector2d(set.position[i][0] + u[2 * i], set.position[i][1] + u[2 * i + 1]);
  const auto gradient_of_kernel = [&](const unsigned int i, const unsigned int j) {
    const Eigen::Vector2d r = x[i] - x[j];
    const double distance = r.norm();
    return Eigen::Vector2d(kernel.first_derivative(distance, set.smoothing_length[i]) / distance *
                           r);
  };
  std::vector<Eigen::Matrix2d> stress_over_rho2(n);
  for (unsigned int i = 0; i < n; ++i)
  {
    Eigen::Matrix2d G = Eigen::Matrix2d::Zero();
    for (unsigned int j = 0; j < n; ++j)
      if (j != i)
        G += set.volume[j] *
             (Eigen::Vector2d(u[2 * j], u[2 * j + 1]) - Eigen::Vector2d(u[2 * i], u[2 * i + 1])) *
             gradient_of_kernel(i, j).transpose();
    const Eigen::Matrix2d eps = 0.5 * (G + G.transpose());
    const double trace = G.trace();
    const Eigen::Matrix2d W = 0.5 * (G - G.transpose());
    const Eigen::Matrix2d rate_terms =
        jaumann ? Eigen::Matrix2d(W * sigma_0 - sigma_0 * W)
                : Eigen::Matrix2d(G * sigma_0 + sigma_0 * G.transpose() - trace * sigma_0);
    const Eigen::Matrix2d sigma =
        sigma_0 + lambda * trace * Eigen::Matrix2d::Identity() + 2 * mu * eps + rate_terms;
    const double rho = 1 - trace;
    stress_over_rho2[i] = sigma / (rho * rho);
  }
  Eigen::VectorXd a = Eigen::VectorXd::Zero(2 * n);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j)
      if (j != i)
        a.segment<2>(2 * i) +=
            set.volume[j] * (stress_over_rho2[i] + stress_over_rho2[j]) * gradient_of_kernel(i, j);
  return a;
}

// The updated-Lagrangian rows are the Jacobian of the nonlinear momentum equation, also at a
// truncated free surface where the neighbourhoods are incomplete and the pre-stressed state is
// no equilibrium (the Jacobian is taken there all the same): central differences of the
// nonlinear accelerations against the assembled operator, all of whose rows are accelerations;
// with the Truesdell and with the Jaumann rate.
TEST(Prestress, UpdatedLagrangianRowsAreTheJacobianOfTheMomentumEquation)
{
  const double nu = 0.3, mu = 1 / (2 * (1 + nu)), lambda = 2 * mu * nu / (1 - 2 * nu);
  const std::array<std::array<double, 3>, 3> stress{{{{0.04, -0.01, 0}}, {{-0.01, -0.02, 0}}}};
  const Domain<2> box =
      prestressed_box<2>({{1.0, 0.8}}, std::vector<BC>(4, BC::free), 1.0, nu, stress);
  for (const bool jaumann : {false, true})
  {
    const auto method =
        create_method<2>("sph-classical", {{"Number of particles", "6"},
                                           {"Smoothing length ratio", "1.3"},
                                           {"Lagrangian form", "updated"},
                                           {"Stress rate", jaumann ? "jaumann" : "truesdell"}});
    const auto& particle_method = dynamic_cast<const ParticleMethod<2>&>(*method);
    const ParticleSet<2> set = particle_method.particles(box, method->resolution(box));
    const DiscreteProblem<2> problem = method->eigenproblem(box, method->resolution(box));
    const unsigned int n_unknowns = 2 * set.size();
    ASSERT_EQ(problem.A.m(), n_unknowns);
    ASSERT_TRUE(problem.B.empty()) << "rows that are accelerations have the identity as mass";

    const auto kernel = create_kernel("cubic-spline", 2);
    Eigen::Matrix2d sigma_0;
    sigma_0 << stress[0][0], stress[0][1], stress[1][0], stress[1][1];
    const double step = 1e-6 * (1.0 / 5);
    double largest = 0.0, worst = 0.0;
    for (unsigned int column = 0; column < n_unknowns; ++column)
    {
      Eigen::VectorXd u = Eigen::VectorXd::Zero(n_unknowns);
      u[column] = step;
      const Eigen::VectorXd forward =
          updated_lagrangian_accelerations(set, *kernel, u, sigma_0, lambda, mu, jaumann);
      u[column] = -step;
      const Eigen::VectorXd backward =
          updated_lagrangian_accelerations(set, *kernel, u, sigma_0, lambda, mu, jaumann);
      const Eigen::VectorXd derivative = (forward - backward) / (2 * step);
      for (unsigned int row = 0; row < n_unknowns; ++row)
      {
        // A = -(d a / d u) / mu: lambda = omega^2 / c_S^2 with rho = 1.
        const double expected = -derivative[row] / mu;
        largest = std::max(largest, std::abs(expected));
        worst = std::max(worst, std::abs(problem.A.el(row, column) - expected));
      }
    }
    EXPECT_GT(largest, 1.0);
    EXPECT_LT(worst, 1e-6 * largest) << (jaumann ? "jaumann" : "truesdell");
  }
}

// The long waves of the corrected total-Lagrangian form converge to the pre-stressed
// continuum that the equation's exact spectrum lists, rho omega^2 = mu |k|^2 + (k . sigma_0 .
// k) (S) or (lambda + 2 mu) |k|^2 + (k . sigma_0 . k) (P), at second order in k dx: the
// lowest waves of the periodic square along x and along y, refined from 24 to 192 spacings.
// (The spectrum's match with the symbol is PeriodicLatticeSpectrumIsTheSymbol.)
TEST(Prestress, LongWavesConvergeToThePrestressedContinuum)
{
  const double nu = 0.3, mu = 1 / (2 * (1 + nu)), ratio = 2 * nu / (1 - 2 * nu);
  const std::array<std::array<double, 3>, 3> stress{{{{0.01, 0, 0}}, {{0, -0.005, 0}}}};
  const Eigen::MatrixXd sigma = over_mu(stress, 2, mu);
  const Domain<2> torus =
      prestressed_box<2>({{1.0, 1.0}}, std::vector<BC>(4, BC::periodic), 1.0, nu, stress);
  const ExactSpectrum<2>& exact = torus.exact_spectrum();
  // The lowest exact eigenvalues, k = 2 pi e_x and 2 pi e_y: S then P along each.
  const std::vector<double> continuum = {
      4 * pi * pi * (1 + sigma(0, 0)), 4 * pi * pi * (1 + sigma(1, 1)),
      4 * pi * pi * (ratio + 2 + sigma(0, 0)), 4 * pi * pi * (ratio + 2 + sigma(1, 1))};
  for (const double lambda : continuum)
  {
    bool listed = false;
    for (unsigned int mode = 1; mode <= 16; ++mode)
      listed = listed || std::abs(std::pow(exact.wavenumber(mode), 2) - lambda) < 1e-12 * lambda;
    EXPECT_TRUE(listed) << lambda;
  }
  // Bonet and Lok's correction makes s(k) / L = k + O(k^3); the classical gradient's long
  // waves carry L^2 = 1.021 at h = 1.3 dx instead and saturate there.
  const double h = 1.3;
  const double moment =
      lattice_sums<2>(dealii::Tensor<1, 2>({1e-6, 0}), "cubic-spline", h).s[0] / 1e-6;
  std::vector<double> errors;
  for (const unsigned int N : {24u, 48u, 96u, 192u})
  {
    double error = 0.0;
    for (unsigned int axis = 0; axis < 2; ++axis)
    {
      dealii::Tensor<1, 2> k;
      k[axis] = 2 * pi / N;
      const Eigen::MatrixXd symbol =
          total_lagrangian_symbol(lattice_sums<2>(k, "cubic-spline", h).s / moment, sigma, ratio);
      // Diagonal along an axis: S in the other component, P in this one.
      error = std::max({error, std::abs(symbol(1 - axis, 1 - axis) * N * N / continuum[axis] - 1),
                        std::abs(symbol(axis, axis) * N * N / continuum[2 + axis] - 1)});
    }
    errors.push_back(error);
  }
  for (std::size_t i = 1; i < errors.size(); ++i)
    EXPECT_NEAR(std::log2(errors[i - 1] / errors[i]), 2.0, 0.05) << "refinement " << i;
}
} // namespace
} // namespace sphfem

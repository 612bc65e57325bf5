#include "operator_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
using namespace sphfem::testing;

/// Interior rows of an operator on a long uniform chain (dx = 1, V = 1) applied to cos(k x)
/// and sin(k x) against the closed-form symbols of formulas section 3.
struct SymbolCase
{
  std::string name;
  std::function<ParticleOperators<1>(const ParticleSet<1>&, const Kernel&)> build;
  /// lambda(theta) = -(symbol of D2), with W evaluated at the chain's smoothing length.
  std::function<double(const Kernel&, double h, double theta)> lambda;
};

/// sum_{j >= 1} term(j) over the support.
double lattice_sum(const Kernel& kernel, const double h, const std::function<double(double)>& term)
{
  double sum = 0.0;
  for (int j = 1; j < kernel.support_factor() * h; ++j)
    sum += term(j);
  return sum;
}

double projection_lambda(const Kernel& W, const double h, const double theta)
{
  return 2 *
         lattice_sum(W, h, [&](double j) { return W.value(j, h) * (1 - std::cos(j * theta)); }) /
         lattice_sum(W, h, [&](double j) { return j * j * W.value(j, h); });
}

const std::vector<SymbolCase> symbol_cases = {
    {"classical_iterated",
     [](const ParticleSet<1>& p, const Kernel& k) {
       return classical_sph_operators(p, k, ClassicalSecondDerivative::iterated);
     },
     [](const Kernel& W, double h, double theta) {
       return std::pow(2 * lattice_sum(W, h,
                                       [&](double j) {
                                         return std::abs(W.first_derivative(j, h)) *
                                                std::sin(j * theta);
                                       }),
                       2);
     }},
    {"classical_direct",
     [](const ParticleSet<1>& p, const Kernel& k) {
       return classical_sph_operators(p, k, ClassicalSecondDerivative::direct);
     },
     [](const Kernel& W, double h, double theta) {
       return 2 * lattice_sum(W, h, [&](double j) {
                return W.second_derivative(j, h) * (1 - std::cos(j * theta));
              });
     }},
    {"brookshaw",
     [](const ParticleSet<1>& p, const Kernel& k) { return brookshaw_operators(p, k); },
     [](const Kernel& W, double h, double theta) {
       return 4 * lattice_sum(W, h, [&](double j) {
                return (1 - std::cos(j * theta)) * std::abs(W.first_derivative(j, h)) / j;
              });
     }},
    {"mfpm", mfpm_case.build, projection_lambda},
    {"mfpm_corrected_a", corrected_a_case.build, projection_lambda},
    {"mfpm_corrected_b", corrected_b_case.build, projection_lambda},
    {"cspm",
     [](const ParticleSet<1>& p, const Kernel& k) {
       return cspm_operators(p, k, CspmSecondDerivativeKernel::W);
     },
     projection_lambda}};

struct SymbolTestCase
{
  SymbolCase symbol;
  std::string kernel;
  double h;
};

class FourierSymbol : public ::testing::TestWithParam<SymbolTestCase>
{
};

TEST_P(FourierSymbol, InteriorRowsMatchClosedForm)
{
  const auto& [symbol, kernel_name, h] = GetParam();
  const auto kernel = create_kernel(kernel_name);
  const unsigned int n = 201;
  ParticleSet<1> particles = bar_particles::uniform(n, n - 1.0, false);
  particles.set_smoothing_lengths(h);
  const ParticleOperators<1> ops = symbol.build(particles, *kernel);
  // Rows whose stencil (twice the support for D1 D1) stays clear of the ends.
  const unsigned int margin = 2 * std::ceil(kernel->support_factor() * h) + 1;

  const double lambda_max = symbol.lambda(*kernel, h, M_PI / 2) + symbol.lambda(*kernel, h, M_PI);
  for (const double theta : {0.3, 1.1, 2.0, 2.7, M_PI})
  {
    const double lambda = symbol.lambda(*kernel, h, theta);
    const auto of_cos =
        apply(ops.laplacian, particles, [&](double x) { return std::cos(theta * x); });
    const auto of_sin =
        apply(ops.laplacian, particles, [&](double x) { return std::sin(theta * x); });
    for (unsigned int i = margin; i + margin < n; ++i)
    {
      const double x = particles.position[i][0];
      EXPECT_NEAR(of_cos[i], -lambda * std::cos(theta * x), 1e-12 * lambda_max)
          << symbol.name << ", theta = " << theta << ", particle " << i;
      EXPECT_NEAR(of_sin[i], -lambda * std::sin(theta * x), 1e-12 * lambda_max)
          << symbol.name << ", theta = " << theta << ", particle " << i;
    }
  }
}

std::vector<SymbolTestCase> all_symbol_cases()
{
  std::vector<SymbolTestCase> cases;
  for (const auto& symbol : symbol_cases)
    for (const auto& [kernel, h] :
         std::vector<std::pair<std::string, double>>{{"cubic-spline", 2.0},
                                                     {"cubic-spline", 1.3},
                                                     {"quintic-spline", 1.5},
                                                     {"wendland-c4", 1.7}})
      // m = 3 needs three neighbours on the end particle's side: 2.6 dx of support have two.
      if (!(symbol.name == "mfpm_corrected_b" && kernel == "cubic-spline" && h < 1.5))
        cases.push_back({symbol, kernel, h});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(
    , FourierSymbol, ::testing::ValuesIn(all_symbol_cases()), [](const auto& info) {
      std::string name = info.param.symbol.name + "_" + info.param.kernel + "_h" +
                         std::to_string(int(std::round(10 * info.param.h)));
      for (char& c : name)
        if (c == '-')
          c = '_';
      return name;
    });

TEST(ThreePointStencil, ProjectionWithSmoothingLengthOfOneSpacingIsLumpedLinearFem)
{
  // formulas section 3: with h = dx every normalised scheme collapses to the 3-point stencil,
  // whose lambda = 2 (1 - cos theta) is the spectrum of lumped linear FEM.
  const auto kernel = create_kernel("cubic-spline");
  for (const double theta : {0.5, 1.5, 3.0})
    EXPECT_NEAR(projection_lambda(*kernel, 1.0, theta), 2 * (1 - std::cos(theta)), 1e-14);
}
} // namespace
} // namespace sphfem

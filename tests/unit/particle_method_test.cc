#include "spectrum_helpers.h"

#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/studies/solve_static.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

Domain<1> bar_with(const BoundaryCondition left, const BoundaryCondition right)
{
  Domain<1> bar;
  bar.conditions[0] = left;
  bar.conditions[1] = right;
  return bar;
}

StaticProblem<1> seed_problem(const BoundaryKind right)
{
  // Formulas section 5: u = sin(pi x) / pi^2 with u(0) = 0 and u(1) = 0 or u'(1) = -1/pi.
  StaticProblem<1> problem;
  if (right == BoundaryKind::neumann)
    problem.boundary[1] = {BoundaryKind::neumann, -1.0 / pi};
  return problem;
}

class CorrectedStatic : public ::testing::TestWithParam<std::string>
{
};

TEST_P(CorrectedStatic, NodalMaxErrorConvergesAtRateTwo)
{
  for (const BoundaryKind right : {BoundaryKind::dirichlet, BoundaryKind::neumann})
  {
    std::vector<double> errors;
    const std::vector<unsigned int> intervals = {20, 40, 80, 160};
    for (const unsigned int n : intervals)
      errors.push_back(
          solve_static(*create_method<1>("mfpm-corrected", {{"Construction", GetParam()}}),
                       Domain<1>(), seed_problem(right), n)
              .error_max);
    for (std::size_t k = 1; k < errors.size(); ++k)
      EXPECT_NEAR(std::log2(errors[k - 1] / errors[k]), 2.0, 0.15)
          << GetParam() << ", " << seed_problem(right).case_name() << ", " << intervals[k - 1]
          << " -> " << intervals[k] << " intervals";
  }
}

INSTANTIATE_TEST_SUITE_P(,
                         CorrectedStatic,
                         ::testing::Values("third-order", "moment-corrected"),
                         [](const auto& info) {
                           return info.param == "third-order" ? "third_order" : "moment_corrected";
                         });

TEST(ParticleSpectrum, BoundaryConditionsFixTheNumberOfModes)
{
  const auto method = create_method<1>("mfpm-corrected", {{"Number of particles", "41"}});
  const auto modes = [&](const Domain<1>& bar) {
    return frequency_ratio_spectrum(
        bar.exact_spectrum(),
        compute_all_eigenvalues(method->eigenproblem(bar, method->resolution(bar))));
  };
  // Each end particle leaves the unknowns: dropped at a fixed end, eliminated through its D1
  // row at a free one.
  EXPECT_EQ(modes(bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed)).n_modes(), 39u);
  EXPECT_EQ(modes(bar_with(BoundaryCondition::fixed, BoundaryCondition::free)).n_modes(), 39u);
  EXPECT_EQ(modes(bar_with(BoundaryCondition::free, BoundaryCondition::fixed)).n_modes(), 39u);
  const auto free_free = modes(bar_with(BoundaryCondition::free, BoundaryCondition::free));
  EXPECT_EQ(free_free.n_modes(), 38u) << "39 unknowns, the rigid mode not counted";
  EXPECT_LT(std::abs(free_free.rigid_mode_lambdas[0]), 1e-8)
      << "difference form: constants cost nothing";
}

TEST(ParticleSpectrum, LowModesConvergeOnEveryBoundaryCondition)
{
  for (const Domain<1>& bar : {bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed),
                               bar_with(BoundaryCondition::fixed, BoundaryCondition::free),
                               bar_with(BoundaryCondition::free, BoundaryCondition::free)})
  {
    std::vector<double> errors;
    for (const unsigned int n : {41u, 81u, 161u})
    {
      const auto method =
          create_method<1>("mfpm-corrected", {{"Number of particles", std::to_string(n)}});
      const auto spectrum = frequency_ratio_spectrum(
          bar.exact_spectrum(),
          compute_all_eigenvalues(method->eigenproblem(bar, method->resolution(bar))));
      errors.push_back(std::abs(spectrum.modes[1].omega_ratio - 1.0));
      EXPECT_EQ(spectrum.modes[1].lambda.imag(), 0.0);
    }
    EXPECT_LT(errors.back(), 1e-3) << bar.boundary_description();
    EXPECT_NEAR(std::log2(errors[1] / errors[2]), 2.0, 0.2) << bar.boundary_description();
  }
}

TEST(ParticleMethod, SingularMomentMatrixNamesTheParticleAndTheRatioThatWouldDo)
{
  const auto method = create_method<1>(
      "mfpm-corrected", {{"Number of particles", "41"}, {"Smoothing length ratio", "1.2"}});
  try
  {
    method->eigenproblem(Domain<1>(), method->resolution(Domain<1>()));
    FAIL() << "a singular moment matrix was solved";
  }
  catch (const InputError& error)
  {
    const std::string message = error.what();
    EXPECT_NE(message.find("particle 0 at x = 0 with 2 neighbours"), std::string::npos) << message;
    EXPECT_NE(message.find("'Smoothing length ratio' 1.2"), std::string::npos) << message;
    const auto advice = message.find("a 'Smoothing length ratio' of ");
    ASSERT_NE(advice, std::string::npos) << message;
    const double suggested = std::stod(message.substr(advice + 30));
    // The suggestion works, and 0.05 less does not.
    for (const double ratio : {suggested - 0.05, suggested})
    {
      const auto retry =
          create_method<1>("mfpm-corrected", {{"Number of particles", "41"},
                                              {"Smoothing length ratio", std::to_string(ratio)}});
      if (ratio == suggested)
        EXPECT_NO_THROW(retry->eigenproblem(Domain<1>(), retry->resolution(Domain<1>())));
      else
        EXPECT_THROW(retry->eigenproblem(Domain<1>(), retry->resolution(Domain<1>())), InputError);
    }
  }
}
} // namespace
} // namespace sphfem

#include "spectrum_helpers.h"

#include <sphfem/core/method.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

FrequencyRatioSpectrum matched(const Domain<1>& bar, const DiscreteProblem<1>& problem)
{
  Eigenpairs pairs = compute_eigenpairs(problem, true);
  return matched_frequency_ratio_spectrum(bar.exact_spectrum(), problem.coordinates,
                                          problem.components, pairs, ModeMatching());
}

TEST(ModeMatching, ExactShapesHaveTheBoundaryConditions)
{
  Domain<1> bar;
  bar.edge_lengths[0] = 2.0;
  for (const auto& [left, right] : {std::pair{BoundaryCondition::fixed, BoundaryCondition::fixed},
                                    std::pair{BoundaryCondition::fixed, BoundaryCondition::free},
                                    std::pair{BoundaryCondition::free, BoundaryCondition::fixed},
                                    std::pair{BoundaryCondition::free, BoundaryCondition::free}})
  {
    bar.conditions[0] = left;
    bar.conditions[1] = right;
    for (unsigned int n = 1; n <= 4; ++n)
    {
      const double step = 1e-6;
      const auto shape = [&](double x) { return testing::exact_shape(bar, n, x); };
      // u = 0 at a fixed end, u' = 0 at a free one; -u'' = k^2 u inside.
      const auto check_end = [&](BoundaryCondition condition, double x, double inward) {
        if (condition == BoundaryCondition::fixed)
          EXPECT_NEAR(shape(x), 0.0, 1e-12);
        else
          EXPECT_NEAR((shape(x + inward * step) - shape(x)) / step, 0.0, 1e-4);
      };
      check_end(left, 0.0, 1.0);
      check_end(right, 2.0, -1.0);
      const double x = 0.77, k = bar.exact_spectrum().wavenumber(n), d = 1e-4;
      EXPECT_NEAR(-(shape(x + d) - 2 * shape(x) + shape(x - d)) / (d * d), k * k * shape(x),
                  1e-5 * k * k);
    }
  }
}

TEST(ModeMatching, QuadraticElementsNeedNoReordering)
{
  // Both branches of FE_Q(2) are one-to-one with the exact modes: matching keeps the sorted
  // numbering and finds nothing spurious.
  const Domain<1> bar;
  const auto problem =
      FiniteElementModel<1>(bar, testing::fe_settings(2, MassMatrix::consistent, 15))
          .eigenproblem();
  const auto sorted =
      frequency_ratio_spectrum(bar.exact_spectrum(), compute_all_eigenvalues(problem));
  const auto by_shape = matched(bar, problem);
  ASSERT_EQ(by_shape.n_modes(), sorted.n_modes());
  for (unsigned int k = 0; k < sorted.n_modes(); ++k)
  {
    EXPECT_FALSE(by_shape.modes[k].spurious) << "mode " << k + 1;
    EXPECT_EQ(by_shape.modes[k].n, sorted.modes[k].n);
    EXPECT_NEAR(by_shape.modes[k].lambda.real(), sorted.modes[k].lambda.real(),
                1e-9 * sorted.modes[k].lambda.real());
    // Well-resolved modes are sampled sines; near the ends of the branches the vertex and
    // midpoint values depart from them.
    if (by_shape.modes[k].n <= 7)
    {
      EXPECT_GT(by_shape.modes[k].mac, 0.99) << "mode " << k + 1;
    }
  }
}

TEST(ModeMatching, FreeFreeRigidModeIsFoundByItsShape)
{
  Domain<1> bar;
  bar.conditions = {BoundaryCondition::free, BoundaryCondition::free};
  const auto spectrum = matched(
      bar,
      FiniteElementModel<1>(bar, testing::fe_settings(1, MassMatrix::lumped, 20)).eigenproblem());
  EXPECT_TRUE(spectrum.has_rigid_modes());
  EXPECT_LT(std::abs(spectrum.rigid_mode_lambdas[0]), 1e-9);
  EXPECT_EQ(spectrum.n_modes(), 20u);
  for (unsigned int n = 1; n <= 20; ++n)
  {
    EXPECT_EQ(spectrum.modes[n - 1].n, n);
    const double theta = n * pi / 20;
    EXPECT_NEAR(spectrum.modes[n - 1].omega_ratio, 2 * std::sin(theta / 2) / theta, 1e-10);
  }
}

TEST(ModeMatching, ClassicalSphZeroEnergyModesAreSpuriousAndPhysicalModesKeepTheirNumbers)
{
  const auto method = create_method<1>("sph-classical", {{"Number of particles", "41"}});
  const Domain<1> bar;
  const DiscreteProblem<1> problem = method->eigenproblem(bar, method->resolution(bar));

  const auto sorted =
      frequency_ratio_spectrum(bar.exact_spectrum(), compute_all_eigenvalues(problem));
  // Sorted, the near-zero modes of D1 D1 come first and shift every physical mode.
  EXPECT_LT(sorted.modes[4].omega_ratio, 0.01);

  const auto spectrum = matched(bar, problem);
  std::set<unsigned int> numbers;
  unsigned int first_spurious = spectrum.n_modes();
  for (unsigned int k = 0; k < spectrum.n_modes(); ++k)
  {
    const SpectrumMode& mode = spectrum.modes[k];
    if (mode.spurious)
    {
      first_spurious = std::min(first_spurious, k);
      continue;
    }
    EXPECT_LT(k, first_spurious) << "physical modes come first";
    EXPECT_TRUE(numbers.insert(mode.n).second) << "exact mode " << mode.n << " claimed twice";
    EXPECT_GE(mode.mac, 0.5);
    EXPECT_GE(mode.omega_ratio, 0.1);
  }
  // The zero-energy modes (the 2-dx family and the two with Re(lambda) < 0) are spurious ...
  unsigned int zero_energy = 0;
  for (const SpectrumMode& mode : spectrum.modes)
    if (mode.lambda.real() < 0.01 * std::pow(mode.n * pi, 2))
    {
      ++zero_energy;
      EXPECT_TRUE(mode.spurious) << "lambda = " << mode.lambda.real();
    }
  EXPECT_GE(zero_energy, 10u);
  // ... so the lowest physical modes keep their exact numbers and are close to exact.
  for (unsigned int n = 1; n <= 3; ++n)
  {
    EXPECT_EQ(spectrum.modes[n - 1].n, n);
    EXPECT_NEAR(spectrum.modes[n - 1].omega_ratio, 1.0, 0.1);
  }
}
} // namespace
} // namespace sphfem

#include "spectrum_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
using testing::fe_settings;
using testing::fem_spectrum;
using testing::observed_rate;

const double pi = std::acos(-1.0);

Domain<1> bar_with(const BoundaryCondition left, const BoundaryCondition right)
{
  Domain<1> bar;
  bar.edge_lengths[0] = 1.5;
  bar.tension = 3.0;
  bar.density = 0.75;
  bar.conditions[0] = left;
  bar.conditions[1] = right;
  return bar;
}

const Domain<1> fixed_fixed = bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed);

// Formulas section 6, p = 1 on a uniform mesh, theta = n pi h_e / L.
double linear_consistent_ratio(const double theta)
{
  return std::sqrt(6.0 * (1.0 - std::cos(theta)) / (2.0 + std::cos(theta))) / theta;
}
double linear_lumped_ratio(const double theta)
{
  return 2.0 * std::sin(theta / 2.0) / theta;
}

TEST(FemSpectrum, FixedEndsAreEliminatedSoModesEqualFreeDofs)
{
  for (unsigned int p = 1; p <= 4; ++p)
  {
    const auto spectrum = fem_spectrum(fixed_fixed, fe_settings(p, MassMatrix::consistent, 7));
    EXPECT_EQ(spectrum.n_modes(), 7 * p - 1) << "p = " << p;
    // No spurious eigenvalue from a constrained row: the lowest mode is the first exact one.
    EXPECT_NEAR(spectrum.modes.front().omega_ratio, 1.0, 0.05);
  }
}

TEST(FemSpectrum, LinearElementsMatchClosedFormsToRoundOff)
{
  for (const unsigned int n_elements : {10u, 37u, 200u})
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      const auto spectrum = fem_spectrum(fixed_fixed, fe_settings(1, mass, n_elements));
      ASSERT_EQ(spectrum.n_modes(), n_elements - 1);
      for (const auto& mode : spectrum.modes)
      {
        const double theta = mode.n * pi / n_elements;
        const double expected = mass == MassMatrix::consistent ? linear_consistent_ratio(theta)
                                                               : linear_lumped_ratio(theta);
        EXPECT_NEAR(mode.omega_ratio / expected, 1.0, 1e-10)
            << n_elements << " elements, mode " << mode.n;
        EXPECT_EQ(mode.lambda.imag(), 0.0);
      }
    }
}

TEST(FemSpectrum, QuadraticElementsSatisfyTheirDispersionRelationOnBothBranches)
{
  // cos(theta) = (3 W^4 - 104 W^2 + 240) / (W^4 + 16 W^2 + 240), W = omega h_e / c.
  // Modes n <= n_e are the acoustic branch at theta = n pi / n_e; the optical branch comes
  // back from theta = pi, at theta = (2 n_e - n) pi / n_e.
  for (const unsigned int n_elements : {8u, 25u, 60u})
  {
    const auto spectrum =
        fem_spectrum(fixed_fixed, fe_settings(2, MassMatrix::consistent, n_elements));
    ASSERT_EQ(spectrum.n_modes(), 2 * n_elements - 1);
    const double h = fixed_fixed.edge_lengths[0] / n_elements;
    for (const auto& mode : spectrum.modes)
    {
      const double W2 = mode.lambda.real() * h * h;
      const double cos_theta = (3 * W2 * W2 - 104 * W2 + 240) / (W2 * W2 + 16 * W2 + 240);
      const double m = mode.n <= n_elements ? mode.n : 2.0 * n_elements - mode.n;
      EXPECT_NEAR(cos_theta, std::cos(m * pi / n_elements), 1e-8)
          << n_elements << " elements, mode " << mode.n;
    }
    // The acoustic end: an element bubble, W^2 = 10 exactly.
    EXPECT_NEAR(spectrum.modes[n_elements - 1].lambda.real() * h * h, 10.0, 1e-9);
  }
}

TEST(FemSpectrum, ConsistentMassReproducesReferenceTable)
{
  // Formulas section 6: omega_h / omega at n/N = 0.25 and 0.5, rounded to four decimals, and
  // at n/N = 0.75, where the table truncates (to 1.194, 1.20, 1.23): an independent assembly
  // with an equispaced Lagrange basis gives 1.19458, 1.20381 and 1.23547 there.
  const double rounded[3][2] = {{1.0259, 1.1027}, {1.0038, 1.0066}, {1.0007, 1.0263}};
  const double truncated[3] = {1.194, 1.20, 1.23};
  const double truncation_step[3] = {1e-3, 1e-2, 1e-2};
  for (unsigned int p = 1; p <= 3; ++p)
  {
    const unsigned int n_elements = 1200 / p;
    const auto spectrum =
        fem_spectrum(fixed_fixed, fe_settings(p, MassMatrix::consistent, n_elements));
    const auto ratio_at = [&](const double fraction) {
      return spectrum.modes[std::lround(fraction * p * n_elements) - 1].omega_ratio;
    };
    EXPECT_NEAR(ratio_at(0.25), rounded[p - 1][0], 5e-5) << "p = " << p;
    EXPECT_NEAR(ratio_at(0.5), rounded[p - 1][1], 5e-5) << "p = " << p;
    EXPECT_GE(ratio_at(0.75), truncated[p - 1]) << "p = " << p;
    EXPECT_LT(ratio_at(0.75), truncated[p - 1] + truncation_step[p - 1]) << "p = " << p;
  }
}

TEST(FemSpectrum, LowModeConvergesAtRateTwoPFromTheRightSide)
{
  // Meshes in the asymptotic range and above round-off (errors 1e-3 .. 1e-11) for mode 2.
  const std::vector<std::vector<unsigned int>> meshes = {
      {16, 32, 64, 128}, {8, 16, 32, 64}, {8, 16, 32}, {4, 8, 16}};
  const unsigned int mode = 2;
  for (unsigned int p = 1; p <= 4; ++p)
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      std::vector<double> errors;
      for (const unsigned int n_elements : meshes[p - 1])
      {
        const double error = fem_spectrum(fixed_fixed, fe_settings(p, mass, n_elements))
                                 .modes[mode - 1]
                                 .omega_ratio -
                             1.0;
        // Consistent mass bounds every frequency from above (Rayleigh-Ritz); lumped lies below.
        if (mass == MassMatrix::consistent)
          EXPECT_GT(error, 0.0) << "p = " << p << ", " << n_elements << " elements";
        else
          EXPECT_LT(error, 0.0) << "p = " << p << ", " << n_elements << " elements";
        errors.push_back(std::abs(error));
      }
      for (std::size_t i = 1; i < errors.size(); ++i)
        EXPECT_NEAR(observed_rate(errors[i - 1], errors[i], meshes[p - 1][i - 1], meshes[p - 1][i]),
                    2.0 * p, 0.1)
            << "p = " << p << (mass == MassMatrix::lumped ? " lumped" : " consistent") << ", "
            << meshes[p - 1][i - 1] << " -> " << meshes[p - 1][i] << " elements";
    }
}

TEST(FemSpectrum, SpectralElementQuadratureGivesTheLumpedSpectrumInOneDimension)
{
  // Gauss-Lobatto quadrature with p + 1 points integrates the 1D stiffness (degree 2p - 2)
  // exactly, so the stiffness of `spectral-element` is that of `lumped` (formulas section 8).
  for (unsigned int p = 1; p <= 8; ++p)
  {
    const auto lumped = fem_spectrum(fixed_fixed, fe_settings(p, MassMatrix::lumped, 12));
    const auto spectral =
        fem_spectrum(fixed_fixed, fe_settings(p, MassMatrix::spectral_element, 12));
    ASSERT_EQ(spectral.n_modes(), lumped.n_modes());
    for (unsigned int k = 0; k < lumped.n_modes(); ++k)
      EXPECT_NEAR(spectral.modes[k].lambda.real(), lumped.modes[k].lambda.real(),
                  1e-11 * lumped.modes[k].lambda.real())
          << "p = " << p << ", mode " << k + 1;
  }
}

TEST(FemSpectrum, FreeEndsGiveLinearClosedFormsAtTheirWavenumbers)
{
  // A free end is a mirror: the bar is half of a longer fixed-fixed bar, so the p = 1 closed
  // forms hold at theta = k_n h_e, with k_n the exact wavenumber of the end conditions.
  const unsigned int n_elements = 40;
  const double h = 1.5 / n_elements;
  for (const Domain<1>& bar : {bar_with(BoundaryCondition::fixed, BoundaryCondition::free),
                               bar_with(BoundaryCondition::free, BoundaryCondition::fixed),
                               bar_with(BoundaryCondition::free, BoundaryCondition::free)})
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      const auto spectrum = fem_spectrum(bar, fe_settings(1, mass, n_elements));
      EXPECT_EQ(spectrum.has_rigid_modes(), bar.has_rigid_mode());
      // Every node is an unknown but the fixed one; the rigid mode is not counted.
      EXPECT_EQ(spectrum.n_modes(), n_elements) << bar.boundary_description();
      for (const auto& mode : spectrum.modes)
      {
        const double theta = bar.exact_spectrum().wavenumber(mode.n) * h;
        const double expected = mass == MassMatrix::consistent ? linear_consistent_ratio(theta)
                                                               : linear_lumped_ratio(theta);
        EXPECT_NEAR(mode.omega_ratio / expected, 1.0, 1e-10)
            << bar.boundary_description() << ", mode " << mode.n;
      }
    }
}

TEST(FemSpectrum, OneFreeEndRecoversExactFrequenciesAsMeshIsRefined)
{
  for (const Domain<1>& bar : {bar_with(BoundaryCondition::fixed, BoundaryCondition::free),
                               bar_with(BoundaryCondition::free, BoundaryCondition::fixed)})
  {
    std::vector<std::vector<double>> errors;
    for (const unsigned int n_elements : {16u, 32u, 64u})
    {
      const auto spectrum = fem_spectrum(bar, fe_settings(2, MassMatrix::consistent, n_elements));
      errors.emplace_back();
      for (unsigned int n = 1; n <= 4; ++n)
        errors.back().push_back(spectrum.modes[n - 1].omega_ratio - 1.0);
    }
    for (unsigned int n = 1; n <= 4; ++n)
    {
      EXPECT_LT(errors.back()[n - 1], 1e-6) << bar.boundary_description() << ", mode " << n;
      EXPECT_NEAR(observed_rate(errors[1][n - 1], errors[2][n - 1], 32, 64), 4.0, 0.1)
          << bar.boundary_description() << ", mode " << n;
    }
  }
}

TEST(FemSpectrum, FreeFreeSkipsItsRigidModeAndRecoversExactFrequencies)
{
  const Domain<1> bar = bar_with(BoundaryCondition::free, BoundaryCondition::free);
  std::vector<std::vector<double>> errors;
  for (const unsigned int n_elements : {16u, 32u, 64u})
  {
    const auto spectrum = fem_spectrum(bar, fe_settings(2, MassMatrix::lumped, n_elements));
    ASSERT_TRUE(spectrum.has_rigid_modes());
    EXPECT_LT(std::abs(spectrum.rigid_mode_lambdas[0]), 1e-9);
    EXPECT_EQ(spectrum.n_modes(), 2 * n_elements) << "all 2 n_e + 1 DoFs but the rigid mode";
    errors.emplace_back();
    for (unsigned int n = 1; n <= 4; ++n)
      errors.back().push_back(1.0 - spectrum.modes[n - 1].omega_ratio);
  }
  for (unsigned int n = 1; n <= 4; ++n)
  {
    EXPECT_LT(errors.back()[n - 1], 1e-6) << "mode " << n;
    EXPECT_NEAR(observed_rate(errors[1][n - 1], errors[2][n - 1], 32, 64), 4.0, 0.1)
        << "mode " << n;
  }
}

TEST(FemSpectrum, PerturbedMeshIsReproducibleAndStillConverges)
{
  FiniteElementSettings settings = fe_settings(1, MassMatrix::consistent, 64);
  settings.node_perturbation = 0.3;
  const auto first = fem_spectrum(fixed_fixed, settings);
  const auto again = fem_spectrum(fixed_fixed, settings);
  settings.random_seed = 2;
  const auto other_seed = fem_spectrum(fixed_fixed, settings);
  const auto uniform = fem_spectrum(fixed_fixed, fe_settings(1, MassMatrix::consistent, 64));

  ASSERT_EQ(first.n_modes(), 63u);
  for (unsigned int i = 0; i < first.n_modes(); ++i)
    EXPECT_EQ(first.modes[i].lambda, again.modes[i].lambda) << "same seed, same mesh";
  EXPECT_NE(first.modes[10].lambda, other_seed.modes[10].lambda);
  EXPECT_NE(first.modes[10].lambda, uniform.modes[10].lambda);
  // Still a conforming Galerkin method: every frequency above exact, low ones accurate.
  for (const auto& mode : first.modes)
    EXPECT_GT(mode.omega_ratio, 1.0 - 1e-12);
  EXPECT_NEAR(first.modes[0].omega_ratio, 1.0, 1e-3);
}
} // namespace
} // namespace sphfem

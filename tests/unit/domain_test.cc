#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

Domain<1>
bar_with(const BoundaryCondition left, const BoundaryCondition right, const double length = 2.0)
{
  Domain<1> bar;
  bar.edge_lengths[0] = length;
  bar.tension = 8.0;
  bar.density = 2.0;
  bar.conditions[0] = left;
  bar.conditions[1] = right;
  return bar;
}

TEST(Bar, WaveSpeedIsSquareRootOfStiffnessOverDensity)
{
  EXPECT_DOUBLE_EQ(bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed).wave_speed(), 2.0);
}

TEST(Bar, FixedFixedWavenumbersAreMultiplesOfPiOverLength)
{
  const Domain<1> bar = bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed);
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), n * pi / 2.0);
  EXPECT_FALSE(bar.has_rigid_mode());
}

TEST(Bar, OneFreeEndGivesOddMultiplesOfHalfPiOverLength)
{
  for (const auto [left, right] : {std::pair{BoundaryCondition::fixed, BoundaryCondition::free},
                                   std::pair{BoundaryCondition::free, BoundaryCondition::fixed}})
  {
    const Domain<1> bar = bar_with(left, right);
    for (unsigned int n = 1; n < 6; ++n)
      EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), (2.0 * n - 1.0) * pi / 4.0);
    EXPECT_FALSE(bar.has_rigid_mode());
  }
}

TEST(Bar, FreeFreeHasRigidModeAndFixedFixedWavenumbers)
{
  const Domain<1> bar = bar_with(BoundaryCondition::free, BoundaryCondition::free);
  EXPECT_TRUE(bar.has_rigid_mode());
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), n * pi / 2.0);
  EXPECT_EQ(bar.boundary_description(), "free-free");
}
} // namespace
} // namespace sphfem

#include <sphfem/core/bar.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

Bar bar_with(const EndCondition left, const EndCondition right, const double length = 2.0)
{
  Bar bar;
  bar.length = length;
  bar.axial_stiffness = 8.0;
  bar.linear_density = 2.0;
  bar.left = left;
  bar.right = right;
  return bar;
}

TEST(Bar, WaveSpeedIsSquareRootOfStiffnessOverDensity)
{
  EXPECT_DOUBLE_EQ(bar_with(EndCondition::fixed, EndCondition::fixed).wave_speed(), 2.0);
}

TEST(Bar, FixedFixedWavenumbersAreMultiplesOfPiOverLength)
{
  const Bar bar = bar_with(EndCondition::fixed, EndCondition::fixed);
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_wavenumber(n), n * pi / 2.0);
  EXPECT_FALSE(bar.has_rigid_mode());
}

TEST(Bar, OneFreeEndGivesOddMultiplesOfHalfPiOverLength)
{
  for (const auto [left, right] : {std::pair{EndCondition::fixed, EndCondition::free},
                                   std::pair{EndCondition::free, EndCondition::fixed}})
  {
    const Bar bar = bar_with(left, right);
    for (unsigned int n = 1; n < 6; ++n)
      EXPECT_DOUBLE_EQ(bar.exact_wavenumber(n), (2.0 * n - 1.0) * pi / 4.0);
    EXPECT_FALSE(bar.has_rigid_mode());
  }
}

TEST(Bar, FreeFreeHasRigidModeAndFixedFixedWavenumbers)
{
  const Bar bar = bar_with(EndCondition::free, EndCondition::free);
  EXPECT_TRUE(bar.has_rigid_mode());
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_wavenumber(n), n * pi / 2.0);
  EXPECT_EQ(bar.end_conditions(), "free-free");
}
} // namespace
} // namespace sphfem

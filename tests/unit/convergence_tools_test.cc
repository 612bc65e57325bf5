#include <sphfem/studies/convergence_tools.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
TEST(ObservedRates, RecoverThePowerOfAPowerLaw)
{
  const std::vector<double> h = {0.4, 0.2, 0.1, 0.03};
  std::vector<double> errors;
  for (const double x : h)
    errors.push_back(7.0 * std::pow(x, 2.5));
  const auto rates = observed_rates(h, errors);
  ASSERT_EQ(rates.size(), 4u);
  EXPECT_TRUE(std::isnan(rates[0]));
  for (std::size_t k = 1; k < 4; ++k)
    EXPECT_NEAR(rates[k], 2.5, 1e-12);
}

TEST(ObservedRates, UndefinedWhereAnErrorVanishes)
{
  const auto rates = observed_rates({1.0, 0.5, 0.25}, {1.0, 0.0, 0.25});
  EXPECT_TRUE(std::isnan(rates[1]));
  EXPECT_TRUE(std::isnan(rates[2]));
}
} // namespace
} // namespace sphfem

#include <sphfem/kernels/kernel.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
class KernelTest : public ::testing::TestWithParam<std::string>
{
protected:
  const std::unique_ptr<Kernel> kernel = create_kernel(GetParam());
  const double h = 0.37;
};

/// The integral of W over the d-dimensional space, radially: int_0^R W(r) |S^(d-1)| r^(d-1) dr
/// (|S^0| = 2: both sides of the origin in 1D), with a 20-point Gauss rule on each interval of
/// length h/2: the piecewise polynomial kernels break only at multiples of h.
double integral_of(const Kernel& kernel, const double h)
{
  const double pi = std::acos(-1.0);
  const double sphere = kernel.dimension == 1 ? 2.0 : kernel.dimension == 2 ? 2 * pi : 4 * pi;
  const dealii::QGauss<1> gauss(20);
  const unsigned int pieces = std::lround(2 * kernel.support_factor());
  double integral = 0.0;
  for (unsigned int piece = 0; piece < pieces; ++piece)
    for (unsigned int k = 0; k < gauss.size(); ++k)
    {
      const double r = (piece + gauss.point(k)[0]) * 0.5 * h;
      integral += gauss.weight(k) * 0.5 * h * sphere * std::pow(r, kernel.dimension - 1) *
                  kernel.value(r, h);
    }
  return integral;
}

TEST_P(KernelTest, HasUnitIntegral)
{
  // The truncated Gaussian misses its tail beyond q = 3: erfc(3) of the mass.
  const double expected = GetParam() == "gaussian" ? 1.0 - std::erfc(3.0) : 1.0;
  EXPECT_NEAR(integral_of(*kernel, h), expected, 1e-12);
}

TEST_P(KernelTest, DerivativesMatchFiniteDifferences)
{
  const double step = 1e-5 * h;
  for (double q = 0.05; q < kernel->support_factor() - 0.01; q += 0.0731)
  {
    const double r = q * h;
    const double first = (kernel->value(r + step, h) - kernel->value(r - step, h)) / (2 * step);
    const double second =
        (kernel->first_derivative(r + step, h) - kernel->first_derivative(r - step, h)) /
        (2 * step);
    const double scale = kernel->value(0.0, h) / h;
    EXPECT_NEAR(kernel->first_derivative(r, h), first, 1e-7 * scale) << "q = " << q;
    EXPECT_NEAR(kernel->second_derivative(r, h), second, 1e-7 * scale / h) << "q = " << q;
  }
}

TEST_P(KernelTest, VanishesOutsideItsSupportAndIsPositiveInside)
{
  const double radius = kernel->support_factor() * h;
  for (const double r : {radius * (1 + 1e-12), 1.5 * radius, 10 * radius})
  {
    EXPECT_EQ(kernel->value(r, h), 0.0) << "r = " << r;
    EXPECT_EQ(kernel->first_derivative(r, h), 0.0);
    EXPECT_EQ(kernel->second_derivative(r, h), 0.0);
  }
  for (double q = 0.0; q < kernel->support_factor() - 1e-3; q += 0.01)
  {
    EXPECT_GT(kernel->value(q * h, h), 0.0) << "q = " << q;
    if (q > 0.0)
    {
      EXPECT_LT(kernel->first_derivative(q * h, h), 0.0) << "decreasing at q = " << q;
    }
  }
  // Smooth at the origin: W'(0) = 0.
  EXPECT_EQ(kernel->first_derivative(0.0, h), 0.0);
}

TEST_P(KernelTest, ScalesWithTheSmoothingLength)
{
  // W(r; h) = W(r / h; 1) / h in 1D.
  for (const double q : {0.0, 0.3, 1.1, 1.9})
    EXPECT_NEAR(kernel->value(q * h, h), kernel->value(q, 1.0) / h, 1e-14 / h);
}

TEST_P(KernelTest, HasUnitIntegralInTwoAndThreeDimensions)
{
  for (const unsigned int dimension : {2u, 3u})
  {
    const auto kernel_d = create_kernel(GetParam(), dimension);
    const double expected =
        GetParam() == "gaussian"
            ? (dimension == 2 ? std::exp(-9.0)
                              : std::erfc(3.0) + 6.0 / std::sqrt(std::acos(-1.0)) * std::exp(-9.0))
            : 0.0;
    EXPECT_NEAR(integral_of(*kernel_d, h), 1.0 - expected, 1e-12) << dimension << "D";
    // h^d scaling, and the 2D/3D Wendland forms still have W'(0) = 0.
    EXPECT_NEAR(kernel_d->value(0.3 * h, h), kernel_d->value(0.3, 1.0) / std::pow(h, dimension),
                1e-13 * kernel_d->value(0.3, 1.0) / std::pow(h, dimension));
    EXPECT_EQ(kernel_d->first_derivative(0.0, h), 0.0);
    const double step = 1e-5 * h;
    const double r = 0.77 * h;
    const double scale = kernel_d->value(0.0, h) / h;
    EXPECT_NEAR(kernel_d->first_derivative(r, h),
                (kernel_d->value(r + step, h) - kernel_d->value(r - step, h)) / (2 * step),
                1e-7 * scale);
    EXPECT_NEAR(
        kernel_d->second_derivative(r, h),
        (kernel_d->first_derivative(r + step, h) - kernel_d->first_derivative(r - step, h)) /
            (2 * step),
        1e-7 * scale / h);
  }
}

INSTANTIATE_TEST_SUITE_P(,
                         KernelTest,
                         ::testing::ValuesIn(dealii::Utilities::split_string_list(kernel_names(),
                                                                                  '|')),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-')
                               c = '_';
                           return name;
                         });
} // namespace
} // namespace sphfem

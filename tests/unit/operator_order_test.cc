#include "operator_helpers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
using namespace sphfem::testing;

const double pi = std::acos(-1.0);

/// Observed orders of every operator kind for sin(pi x) on uniform particles, cubic spline,
/// h = 2 dx: the figures of the table of observed orders in doc/method-kinds.md.
struct OrderCase
{
  OperatorCase kind;
  double first_all;       ///< D1, max over all particles
  double second_all;      ///< D2, max over all particles (-1: the error grows like 1/dx)
  double second_interior; ///< D2, particles at least 8 dx from the ends
};

std::ostream& operator<<(std::ostream& out, const OrderCase& order)
{
  return out << order.kind.name;
}

const OrderCase order_cases[] = {
    {{"sph_classical_iterated",
      [](const ParticleSet<1>& p, const Kernel& k) {
        return classical_sph_operators(p, k, ClassicalSecondDerivative::iterated);
      },
      0},
     0,
     -1,
     2},
    {{"sph_classical_direct",
      [](const ParticleSet<1>& p, const Kernel& k) {
        return classical_sph_operators(p, k, ClassicalSecondDerivative::direct);
      },
      0},
     0,
     -1,
     2},
    {{"sph_brookshaw",
      [](const ParticleSet<1>& p, const Kernel& k) { return brookshaw_operators(p, k); }, 0},
     0,
     -1,
     2},
    {{"cspm_W",
      [](const ParticleSet<1>& p, const Kernel& k) {
        return cspm_operators(p, k, CspmSecondDerivativeKernel::W);
      },
      0},
     2,
     1,
     2},
    {{"cspm_W_second",
      [](const ParticleSet<1>& p, const Kernel& k) {
        return cspm_operators(p, k, CspmSecondDerivativeKernel::W_second);
      },
      0},
     2,
     1,
     2},
    {{"fpm", [](const ParticleSet<1>& p, const Kernel& k) { return fpm_operators(p, k); }, 0},
     2,
     1,
     2},
    {{"rkpm_linear",
      [](const ParticleSet<1>& p, const Kernel& k) { return rkpm_operators(p, k, 1); }, 0},
     2,
     1,
     2},
    {{"rkpm_quadratic",
      [](const ParticleSet<1>& p, const Kernel& k) { return rkpm_operators(p, k, 2); }, 0},
     2,
     1,
     2},
    {mfpm_case, 2, 1, 2},
    {corrected_a_case, 2, 2, 2},
    {corrected_b_case, 4, 2, 2}};

struct Errors
{
  double first_all = 0, second_all = 0, second_interior = 0;
};

Errors errors_of(const OperatorCase& kind, const ParticleSet<1>& particles)
{
  const auto kernel = create_kernel("cubic-spline");
  const ParticleOperators<1> ops = kind.build(particles, *kernel);
  const auto f = [](double x) { return std::sin(pi * x); };
  const auto d1 = apply(ops.gradient[0], particles, f);
  const auto d2 = apply(ops.laplacian, particles, f);
  Errors errors;
  const double dx = 1.0 / (particles.size() - 1);
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const double x = particles.position[i][0];
    const double second = std::abs(d2[i] + pi * pi * std::sin(pi * x));
    errors.first_all = std::max(errors.first_all, std::abs(d1[i] - pi * std::cos(pi * x)));
    errors.second_all = std::max(errors.second_all, second);
    if (x > 8 * dx * (1 - 1e-9) && x < 1 - 8 * dx * (1 - 1e-9))
      errors.second_interior = std::max(errors.second_interior, second);
  }
  return errors;
}

class OperatorOrder : public ::testing::TestWithParam<OrderCase>
{
};

TEST_P(OperatorOrder, OnUniformParticles)
{
  const OrderCase& order = GetParam();
  std::vector<Errors> errors;
  const std::vector<unsigned int> intervals = {40, 80, 160, 320};
  for (const unsigned int n : intervals)
    errors.push_back(errors_of(
        order.kind, particles_with_ratio(bar_particles::uniform(n + 1, 1.0, false), 2.0)));
  for (std::size_t k = 1; k < errors.size(); ++k)
  {
    const auto rate = [&](double Errors::*member) {
      return std::log2(errors[k - 1].*member / errors[k].*member);
    };
    const std::string step =
        std::to_string(intervals[k - 1]) + " -> " + std::to_string(intervals[k]);
    EXPECT_NEAR(rate(&Errors::first_all), order.first_all, 0.15) << "D1, all particles, " << step;
    EXPECT_NEAR(rate(&Errors::second_all), order.second_all, 0.15) << "D2, all particles, " << step;
    EXPECT_NEAR(rate(&Errors::second_interior), order.second_interior, 0.15)
        << "D2, interior, " << step;
  }
}

INSTANTIATE_TEST_SUITE_P(, OperatorOrder, ::testing::ValuesIn(order_cases), [](const auto& info) {
  return info.param.kind.name;
});

TEST(PerturbedOperatorOrder, ThirdOrderCorrectionStaysSecondOrderOnPerturbedParticles)
{
  // The m = 3 expansion cancels the odd moments that irregular spacing leaves; m = 2 kinds
  // drop to first order or below there.
  std::vector<double> errors;
  const std::vector<unsigned int> intervals = {40, 80, 160, 320};
  for (const unsigned int n : intervals)
    errors.push_back(
        errors_of(corrected_b_case,
                  particles_with_ratio(bar_particles::perturbed(n + 1, 1.0, 0.2, 3), 2.0))
            .second_all);
  for (std::size_t k = 1; k < errors.size(); ++k)
    EXPECT_NEAR(std::log2(errors[k - 1] / errors[k]), 2.0, 0.15)
        << intervals[k - 1] << " -> " << intervals[k];
}
} // namespace
} // namespace sphfem

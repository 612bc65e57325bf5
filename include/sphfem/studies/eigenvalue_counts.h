#pragma once

#include <complex>
#include <vector>

namespace sphfem
{
/// What decides whether an explicit time integrator can use an operator's spectrum.
struct EigenvalueCounts
{
  /// Modes with |Im lambda| above complex_tolerance times the largest |lambda|: a repeated
  /// real eigenvalue of a non-symmetric matrix splits into a round-off pair (1e-16 of the
  /// spectrum on the cube), which is not a complex mode.
  unsigned int complex = 0;
  unsigned int negative_real = 0;
  /// Real modes with 0 <= lambda < lambda_1 / 10, less than a tenth of the lowest exact
  /// mode's energy: the zero-energy (hourglass) modes of a particle operator.
  unsigned int near_zero = 0;
  double largest_magnitude = 0.0;

  static constexpr double complex_tolerance = 1e-10;

  /// Whether lambda counts as real in a spectrum whose largest |lambda| is `largest`.
  static bool is_real(std::complex<double> lambda, double largest)
  {
    return std::abs(lambda.imag()) <= complex_tolerance * largest;
  }
};

/// The counts of `eigenvalues`; `lowest_exact` is the exact lambda_1 (NaN when unknown: no
/// near-zero count).
EigenvalueCounts count_eigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                   double lowest_exact);
} // namespace sphfem

#pragma once

#include <complex>
#include <limits>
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
  /// Modes with Re lambda < 0, but for the real ones within the zero-energy tolerance.
  unsigned int negative_real = 0;
  /// Real modes with 0 <= lambda (or a zero-energy one, whatever the sign of its round-off)
  /// below lambda_1 / 10, less than a tenth of the lowest exact mode's energy: the zero-energy
  /// (hourglass) modes of a particle operator and the short waves next to them.
  unsigned int near_zero = 0;
  /// Real modes with |lambda| below zero_energy_tolerance times the largest |lambda| of the
  /// whole spectrum: modes without energy, rigid-body modes not among them (the harness sets
  /// those apart before counting).
  unsigned int zero_energy = 0;
  /// Real modes with 0 <= lambda (or a zero-energy one) below soft_tolerance times the largest
  /// |lambda| and below half the lowest exact one (the zero-energy ones included): short waves
  /// that cost almost no energy.
  unsigned int soft = 0;
  double largest_magnitude = 0.0;

  static constexpr double zero_energy_tolerance = 1e-10;
  static constexpr double soft_tolerance = 1e-3;

  static constexpr double complex_tolerance = 1e-10;

  /// Whether lambda counts as real in a spectrum whose largest |lambda| is `largest`.
  static bool is_real(std::complex<double> lambda, double largest)
  {
    return std::abs(lambda.imag()) <= complex_tolerance * largest;
  }
};

/// The counts of `eigenvalues`; `lowest_exact` is the exact lambda_1 (NaN when unknown: no
/// near-zero or soft count); `highest` the largest |lambda| of the whole spectrum when
/// `eigenvalues` are some of it (NaN: the largest of them).
EigenvalueCounts count_eigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                   double lowest_exact,
                                   double highest = std::numeric_limits<double>::quiet_NaN());
} // namespace sphfem

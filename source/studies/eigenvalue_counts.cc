#include <sphfem/studies/eigenvalue_counts.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
EigenvalueCounts count_eigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                   const double lowest_exact,
                                   const double highest)
{
  EigenvalueCounts counts;
  for (const auto& lambda : eigenvalues)
    counts.largest_magnitude = std::max(counts.largest_magnitude, std::abs(lambda));
  const double largest = std::isnan(highest) ? counts.largest_magnitude : highest;
  for (const auto& lambda : eigenvalues)
  {
    const bool real = EigenvalueCounts::is_real(lambda, counts.largest_magnitude);
    counts.complex += !real;
    // A zero of a semi-definite operator may come out as -1e-14: a zero, not a negative mode.
    counts.negative_real +=
        lambda.real() < 0.0 &&
        !(real && std::abs(lambda.real()) < EigenvalueCounts::zero_energy_tolerance * largest);
    const bool zero = std::abs(lambda.real()) < EigenvalueCounts::zero_energy_tolerance * largest;
    // A zero counts whichever sign its round-off gave it.
    counts.near_zero +=
        real && (lambda.real() >= 0.0 || zero) && lambda.real() < 0.1 * lowest_exact;
    counts.zero_energy += real && zero;
    // Below half the lowest exact one, where no physical mode of a resolved spectrum lies (a
    // lumped FE_Q(1) bar's first mode is a little below exact, not soft).
    counts.soft += real && (lambda.real() >= 0.0 || zero) &&
                   lambda.real() < EigenvalueCounts::soft_tolerance * largest &&
                   lambda.real() < 0.5 * lowest_exact;
  }
  return counts;
}
} // namespace sphfem

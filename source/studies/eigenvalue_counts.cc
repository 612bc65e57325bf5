#include <sphfem/studies/eigenvalue_counts.h>

#include <algorithm>

namespace sphfem
{
EigenvalueCounts count_eigenvalues(const std::vector<std::complex<double>>& eigenvalues,
                                   const double lowest_exact)
{
  EigenvalueCounts counts;
  for (const auto& lambda : eigenvalues)
    counts.largest_magnitude = std::max(counts.largest_magnitude, std::abs(lambda));
  for (const auto& lambda : eigenvalues)
  {
    const bool real = EigenvalueCounts::is_real(lambda, counts.largest_magnitude);
    counts.complex += !real;
    counts.negative_real += lambda.real() < 0.0;
    counts.near_zero += real && lambda.real() >= 0.0 && lambda.real() < 0.1 * lowest_exact;
  }
  return counts;
}
} // namespace sphfem

#pragma once

#include <sphfem/studies/eigenvalue_counts.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// What the atlas and the verdict read of one configuration's spectrum.
struct SpectrumDigest
{
  std::string label;
  /// The label in `Methods` it comes from, and the entries its sweep sets (empty if none).
  std::string base_label;
  std::vector<std::pair<std::string, std::string>> swept;
  FrequencyRatioSpectrum spectrum;
  EigenvalueCounts counts;
  double dt_crit = 0.0;
  /// Whether dt_crit comes from an upper bound of the eigenvalues: a stable step below the
  /// critical one (`Highest eigenvalue = bound`, or `auto` on a large problem).
  bool dt_crit_is_lower_bound = false;
};
} // namespace sphfem

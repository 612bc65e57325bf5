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
};
} // namespace sphfem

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

  /// The fraction of the computed modes (of known exact frequency) within `tolerance` of
  /// exact, spurious ones counting as not.
  double fraction_within(double tolerance) const;

  /// The smallest exact mode number n whose computed frequency is off by more than
  /// `tolerance`, spurious modes aside; 0 if every computed one is within it.
  unsigned int first_mode_off(double tolerance) const;

  unsigned int spurious() const;
};
} // namespace sphfem

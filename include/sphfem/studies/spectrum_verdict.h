#pragma once

#include <sphfem/core/result_file.h>
#include <sphfem/studies/spectrum_digest.h>

#include <string>
#include <vector>

namespace sphfem
{
/// One configuration against the baseline with its number of modes.
struct Verdict
{
  const SpectrumDigest* configuration = nullptr;
  /// The configuration of the baseline with as many modes; nullptr if there is none.
  const SpectrumDigest* baseline = nullptr;
  double within_1_percent = 0.0, within_5_percent = 0.0;
  unsigned int first_mode_off_1_percent = 0;

  /// At least the baseline's fraction of modes within 1%, and at least its dt_crit.
  bool as_accurate() const;
  bool as_large_a_time_step() const;
  bool competitive() const { return as_accurate() && as_large_a_time_step(); }
};

/// Every configuration but the baseline's (those of the label `baseline_label` in `Methods`)
/// against the baseline configuration with the same number of modes (the same nodes).
std::vector<Verdict> spectrum_verdicts(const std::vector<SpectrumDigest>& digests,
                                       const std::string& baseline_label);

/// verdict.csv.
ResultFile verdict_table(const std::vector<Verdict>& verdicts);

/// The summary's section: the table and which configurations are competitive.
std::string verdict_section(const std::vector<Verdict>& verdicts,
                            const std::string& baseline_label);
} // namespace sphfem

#include <sphfem/output/csv_table.h>
#include <sphfem/studies/spectrum_verdict.h>

#include <algorithm>
#include <iomanip>
#include <sstream>

namespace sphfem
{
bool Verdict::as_accurate() const
{
  return baseline != nullptr && within_1_percent >= baseline->spectrum.fraction_within(0.01);
}

bool Verdict::as_large_a_time_step() const
{
  return baseline != nullptr && configuration->dt_crit >= baseline->dt_crit;
}

std::vector<Verdict> spectrum_verdicts(const std::vector<SpectrumDigest>& digests,
                                       const std::string& baseline_label)
{
  std::vector<Verdict> verdicts;
  for (const SpectrumDigest& digest : digests)
  {
    if (digest.base_label == baseline_label)
      continue;
    Verdict verdict;
    verdict.configuration = &digest;
    for (const SpectrumDigest& candidate : digests)
      if (candidate.base_label == baseline_label &&
          candidate.spectrum.total_modes == digest.spectrum.total_modes)
      {
        verdict.baseline = &candidate;
        break;
      }
    verdict.within_1_percent = digest.spectrum.fraction_within(0.01);
    verdict.within_5_percent = digest.spectrum.fraction_within(0.05);
    verdict.first_mode_off_1_percent = digest.spectrum.first_mode_off(0.01);
    verdicts.push_back(verdict);
  }
  return verdicts;
}

ResultFile verdict_table(const std::vector<Verdict>& verdicts)
{
  CsvTable table({"method", "N", "within_1pct", "within_5pct", "first_mode_off_1pct", "dt_crit",
                  "baseline", "baseline_within_1pct", "baseline_dt_crit", "dt_crit_ratio",
                  "as_accurate", "as_large_dt_crit", "competitive"});
  for (const Verdict& verdict : verdicts)
  {
    const SpectrumDigest& digest = *verdict.configuration;
    table.new_row()
        .add(digest.label)
        .add(digest.spectrum.total_modes)
        .add(verdict.within_1_percent)
        .add(verdict.within_5_percent);
    if (verdict.first_mode_off_1_percent > 0)
      table.add(verdict.first_mode_off_1_percent);
    else
      table.add(std::string());
    table.add(digest.dt_crit);
    if (verdict.baseline == nullptr)
      for (int column = 0; column < 7; ++column)
        table.add(std::string());
    else
      table.add(verdict.baseline->label)
          .add(verdict.baseline->spectrum.fraction_within(0.01))
          .add(verdict.baseline->dt_crit)
          .add(digest.dt_crit / verdict.baseline->dt_crit)
          .add(verdict.as_accurate() ? 1u : 0u)
          .add(verdict.as_large_a_time_step() ? 1u : 0u)
          .add(verdict.competitive() ? 1u : 0u);
  }
  return {"verdict.csv", table.str()};
}

std::string verdict_section(const std::vector<Verdict>& verdicts, const std::string& baseline_label)
{
  std::ostringstream text;
  text << "\n### Verdict against " << baseline_label << "\n\n"
       << "Each configuration against the configuration of '" << baseline_label
       << "' with as many modes (the same nodes): the fractions of its computed modes within 1% "
          "and 5% of exact (spurious ones counted as not), the first mode off by more than 1%, "
          "and dt_crit over the baseline's. Competitive: at least the baseline's fraction within "
          "1% and at least its dt_crit. Data: [verdict.csv](verdict.csv).\n\n"
       << "| configuration | N | within 1% | within 5% | first mode off 1% | baseline | baseline "
          "within 1% | dt_crit / baseline's | competitive |\n"
          "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> competitive;
  for (const Verdict& verdict : verdicts)
  {
    const SpectrumDigest& digest = *verdict.configuration;
    text << "| " << digest.label << " | " << digest.spectrum.total_modes << " | "
         << std::setprecision(3) << 100 * verdict.within_1_percent << "% | "
         << 100 * verdict.within_5_percent << "% | "
         << (verdict.first_mode_off_1_percent > 0 ? std::to_string(verdict.first_mode_off_1_percent)
                                                  : std::string("none"))
         << " | ";
    if (verdict.baseline == nullptr)
      text << "none with " << digest.spectrum.total_modes << " modes | - | - | - |\n";
    else
    {
      text << verdict.baseline->label << " | "
           << 100 * verdict.baseline->spectrum.fraction_within(0.01) << "% | "
           << std::setprecision(4) << digest.dt_crit / verdict.baseline->dt_crit << " | "
           << (verdict.competitive() ? "yes" : "no") << " |\n";
      if (verdict.competitive())
        competitive.push_back(digest.label);
    }
  }
  text << "\n";
  std::vector<std::string> bounded;
  for (const Verdict& verdict : verdicts)
    for (const SpectrumDigest* digest : {verdict.configuration, verdict.baseline})
      if (digest && digest->dt_crit_is_lower_bound &&
          std::find(bounded.begin(), bounded.end(), digest->label) == bounded.end())
        bounded.push_back(digest->label);
  if (!bounded.empty())
  {
    text << "The dt_crit of";
    for (std::size_t b = 0; b < bounded.size(); ++b)
      text << (b ? ", " : " ") << bounded[b];
    text << " comes from the upper bound of the eigenvalues: a stable step below the critical "
            "one, so that its ratio is a bound too ('Highest eigenvalue = iteration' gives the "
            "critical step).\n\n";
  }
  if (competitive.empty())
    text << "No configuration is competitive with " << baseline_label << ".\n";
  else
  {
    text << competitive.size() << " of " << verdicts.size()
         << " configurations are competitive with " << baseline_label << ":";
    for (std::size_t c = 0; c < competitive.size(); ++c)
      text << (c ? ", " : " ") << competitive[c];
    text << ".\n";
  }
  return text.str();
}
} // namespace sphfem

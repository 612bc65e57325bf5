#include <sphfem/studies/eigenvalue_counts.h>
#include <sphfem/studies/spectrum_verdict.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
/// A digest of `ratios` (omega_h / omega of modes 1, 2, ...) with dt_crit `dt`.
SpectrumDigest digest(const std::string& label,
                      const std::string& base,
                      const std::vector<double>& ratios,
                      const double dt)
{
  SpectrumDigest d;
  d.label = label;
  d.base_label = base;
  d.spectrum.total_modes = ratios.size();
  for (std::size_t n = 0; n < ratios.size(); ++n)
    d.spectrum.modes.push_back({static_cast<unsigned int>(n + 1), {ratios[n], 0.0}, ratios[n]});
  d.dt_crit = dt;
  return d;
}

// The counts a spectrum's summary gives: a zero that round-off made -1e-14 is a zero-energy and
// a near-zero mode, not a negative one; a truly negative or complex mode is counted as such.
TEST(EigenvalueCounts, AZeroCountsWhateverTheSignOfItsRoundOff)
{
  const double lowest_exact = 10.0;
  const std::vector<std::complex<double>> eigenvalues = {
      {-1e-14, 0.0}, {1e-14, 0.0}, {0.5, 0.0},   {-0.5, 0.0},  {3.0, 0.0},
      {12.0, 0.0},   {20.0, 1.0},  {20.0, -1.0}, {1000.0, 0.0}};
  const EigenvalueCounts counts = count_eigenvalues(eigenvalues, lowest_exact);
  EXPECT_EQ(counts.zero_energy, 2u);
  EXPECT_EQ(counts.near_zero, 3u) << "the two zeros and 0.5";
  EXPECT_EQ(counts.negative_real, 1u) << "-0.5 only";
  EXPECT_EQ(counts.complex, 2u);
  EXPECT_EQ(counts.soft, 3u) << "the zeros and 0.5, below 1e-3 of 1000 and half of 10";
}

TEST(SpectrumVerdict, PairsEachConfigurationWithTheBaselineOfItsSize)
{
  const std::vector<SpectrumDigest> digests = {
      digest("p[N=4]", "p", {1.0, 1.005, 0.97, 0.8}, 0.3),
      digest("p[N=3]", "p", {1.0, 0.99, 0.9}, 0.2),
      digest("p[N=5]", "p", {1.0, 1.0, 1.0, 1.0, 1.0}, 0.1),
      digest("fe[N=4]", "fe", {1.0, 1.02, 1.04, 1.2}, 0.25),
      digest("fe[N=3]", "fe", {1.0, 1.001, 1.005}, 0.25),
  };
  const auto verdicts = spectrum_verdicts(digests, "fe");
  ASSERT_EQ(verdicts.size(), 3u);

  EXPECT_EQ(verdicts[0].baseline->label, "fe[N=4]");
  EXPECT_DOUBLE_EQ(verdicts[0].within_1_percent, 0.5);
  EXPECT_DOUBLE_EQ(verdicts[0].within_5_percent, 0.75);
  EXPECT_EQ(verdicts[0].first_mode_off_1_percent, 3u);
  EXPECT_TRUE(verdicts[0].as_accurate()) << "2 of 4 against the baseline's 1 of 4";
  EXPECT_TRUE(verdicts[0].as_large_a_time_step());
  EXPECT_TRUE(verdicts[0].competitive());

  EXPECT_EQ(verdicts[1].baseline->label, "fe[N=3]");
  EXPECT_FALSE(verdicts[1].as_accurate()) << "2 of 3 against the baseline's 3 of 3";
  EXPECT_FALSE(verdicts[1].as_large_a_time_step());
  EXPECT_FALSE(verdicts[1].competitive());

  EXPECT_EQ(verdicts[2].baseline, nullptr) << "no baseline with 5 modes";
  EXPECT_EQ(verdicts[2].first_mode_off_1_percent, 0u);
  EXPECT_FALSE(verdicts[2].competitive());

  const std::string table = verdict_table(verdicts).content;
  EXPECT_NE(table.find("p[N=4],4,0.5,0.75,3,0.29999999999999999,fe[N=4],0.25,0.25,1.2,1,1,1\n"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("p[N=5],5,1,1,,0.10000000000000001,,,,,,,\n"), std::string::npos) << table;
  EXPECT_NE(verdict_section(verdicts, "fe")
                .find("1 of 3 configurations are competitive with fe: "
                      "p[N=4]."),
            std::string::npos);
}

TEST(SpectrumVerdict, SaysWhichTimeStepsAreBounds)
{
  std::vector<SpectrumDigest> digests = {digest("p", "p", {1.0, 1.0}, 0.3),
                                         digest("fe", "fe", {1.0, 1.0}, 0.25)};
  EXPECT_EQ(verdict_section(spectrum_verdicts(digests, "fe"), "fe").find("upper bound"),
            std::string::npos);
  digests[1].dt_crit_is_lower_bound = true;
  EXPECT_NE(verdict_section(spectrum_verdicts(digests, "fe"), "fe")
                .find("The dt_crit of fe comes from the upper bound of the eigenvalues"),
            std::string::npos);
}

TEST(SpectrumVerdict, SpuriousModesAreNotAccurate)
{
  SpectrumDigest d = digest("p", "p", {1.0, 1.0, 1.0, 1.0}, 1.0);
  d.spectrum.modes[1].spurious = true;
  d.spectrum.modes[3].omega_ratio = std::nan("");
  EXPECT_DOUBLE_EQ(d.spectrum.fraction_within(0.01), 2.0 / 3.0)
      << "of the modes with a known frequency";
  EXPECT_EQ(d.spectrum.first_mode_off(0.01), 0u);
  EXPECT_EQ(d.spectrum.n_spurious(), 1u);
}
} // namespace
} // namespace sphfem

#include "run_helpers.h"

#include <cmath>

namespace sphfem::testing
{
namespace
{
using ElasticRun = RunTest;

const double pi = std::acos(-1.0);

/// The rate of `mode` over the finest doubling of frequency-convergence.csv for `method`.
double finest_rate(const Csv& frequencies, const std::string& method, const std::string& mode)
{
  const auto rows = rows_where(frequencies, {{"method", method}, {"mode", mode}});
  EXPECT_GE(rows.size(), 2u) << method;
  return frequencies.number(rows.back(), "rate");
}

TEST_F(ElasticRun, RollerSquareHasItsPAndSBranchesAndConvergesAtTwiceTheDegree)
{
  const fs::path output = run_parameter_file("elastic-roller-square");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  ASSERT_EQ(spectrum.header.back(), "branch");
  // nu = 0.3: (c_P / c_S)^2 = (lambda + 2 mu) / mu = 2 (1 - nu) / (1 - 2 nu) = 3.5.
  const double ratio2 = 3.5;
  for (const std::string method : {"q1", "q2", "q3", "q1-lumped"})
  {
    const auto rows = rows_where(spectrum, {{"method", method}});
    ASSERT_EQ(rows.size(), 1150u) << method << ": every unknown a mode, none rigid";
    // Mode 1 is S (1, 1), lambda = 2 pi^2; modes 2 and 3 are P (1, 0) and (0, 1),
    // lambda = 3.5 pi^2; mode 4 S (1, 2).
    const std::vector<std::pair<std::string, double>> expected = {
        {"S", 2 * pi * pi}, {"P", ratio2 * pi * pi}, {"P", ratio2 * pi * pi}, {"S", 5 * pi * pi}};
    for (std::size_t k = 0; k < expected.size(); ++k)
    {
      const auto row = rows.at(k);
      EXPECT_EQ(spectrum.rows[row].at("branch"), expected[k].first) << method << ", mode " << k + 1;
      const double ratio = spectrum.number(row, "omega_ratio");
      EXPECT_NEAR(spectrum.number(row, "lambda_re"), std::pow(ratio, 2) * expected[k].second,
                  1e-9 * expected[k].second)
          << method << ": omega_ratio compares with the closed form";
      EXPECT_NEAR(ratio, 1.0, method == "q1" || method == "q1-lumped" ? 0.01 : 1e-3) << method;
      EXPECT_EQ(ratio > 1.0, method != "q1-lumped") << method;
    }
  }
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  EXPECT_EQ(summary.rows.at(rows_where(summary, {{"method", "q1"}}).at(0)).at("spurious"), "0");
  // The lowest modes converge at rate 2p.
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  for (const auto& [method, p] :
       std::map<std::string, double>{{"q1", 1}, {"q2", 2}, {"q3", 3}, {"q1-lumped", 1}})
    for (const std::string mode : {"1", "6"})
      EXPECT_NEAR(finest_rate(frequencies, method, mode), 2 * p, 0.1) << method << ", " << mode;
  // The mode shapes: a vector field with the stresses in ParaView, the deformed grid drawn.
  const std::string vtu = read_text(output / "modes-q2.vtu");
  EXPECT_NE(vtu.find("Name=\"mode_1\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"mode_1_von_mises\""), std::string::npos);
  const std::string sheet = read_text(output / "modes-q2.gp");
  EXPECT_NE(sheet.find("mode 1 (S), omega_h / omega = "), std::string::npos);
  EXPECT_NE(sheet.find("with lines"), std::string::npos) << "the grid lines";
  const std::string report = read_text(output / "summary.md");
  EXPECT_NE(report.find("| q1 | S |"), std::string::npos) << "the table by branch";
  EXPECT_NE(report.find("c_P = 1.16024, c_S = 0.620174"), std::string::npos);
}

TEST_F(ElasticRun, LambStripMatchesRayleighLambRootsWithItsTwoTranslationsSkipped)
{
  RunResult result;
  const fs::path output = run_parameter_file("elastic-lamb-strip", "", &result);
  EXPECT_NE(result.out.find("2 rigid-body modes"), std::string::npos) << result.out;
  const Csv spectrum = read_csv(output / "spectrum.csv");
  for (const std::string method : {"q1", "q2", "q3"})
  {
    const auto rows = rows_where(spectrum, {{"method", method}});
    // 2 x (p n) x (p n / 4 + 1) unknowns, less the two translations.
    ASSERT_EQ(rows.size(), 1246u) << method;
    // The flexural pair (cos and sin of k = pi) comes first, then A0 at k = 2 pi and S0 at
    // k = pi.
    for (std::size_t k = 0; k < 4; ++k)
      EXPECT_EQ(spectrum.rows[rows[k]].at("branch"), "A0") << method << ", mode " << k + 1;
    EXPECT_EQ(spectrum.rows[rows[4]].at("branch"), "S0") << method;
  }
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  for (const auto& [method, p] : std::map<std::string, double>{{"q1", 1}, {"q2", 2}, {"q3", 3}})
    for (const std::string mode : {"1", "10"})
      EXPECT_NEAR(finest_rate(frequencies, method, mode), 2 * p, 0.1) << method << ", " << mode;
}

TEST_F(ElasticRun, StaticManufacturedSolutionConvergesAtPPlusOneAndP)
{
  const fs::path output = run_parameter_file("elastic-static");
  const Csv convergence = read_csv(output / "convergence.csv");
  for (const auto& [method, p] : std::map<std::string, double>{{"q1", 1}, {"q2", 2}, {"q3", 3}})
    for (const std::string case_name : {"dirichlet", "mixed"})
    {
      const auto rows = rows_where(convergence, {{"method", method}, {"case", case_name}});
      ASSERT_EQ(rows.size(), 4u);
      EXPECT_NEAR(convergence.number(rows.back(), "rate_l2"), p + 1, 0.05)
          << method << ", " << case_name;
      EXPECT_NEAR(convergence.number(rows.back(), "rate_h1"), p, 0.05)
          << method << ", " << case_name;
    }
}
} // namespace
} // namespace sphfem::testing

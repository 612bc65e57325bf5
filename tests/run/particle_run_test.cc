#include "run_helpers.h"

#include <algorithm>
#include <cmath>

namespace sphfem::testing
{
namespace
{
using ParticleRun = RunTest;

/// omega_ratio by method, in mode order.
std::map<std::string, std::vector<double>> ratios_by_method(const Csv& csv)
{
  std::map<std::string, std::vector<double>> ratios;
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
    ratios[csv.rows[row].at("method")].push_back(csv.number(row, "omega_ratio"));
  return ratios;
}

TEST_F(ParticleRun, SeedFigureThreeOrdersTheMethodsAsThePaperSays)
{
  const RunResult result =
      sphfem("'" + (source_dir / "parameter-files/seed-figure-3.prm").string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const auto ratios = ratios_by_method(read_csv(work / "output/seed-figure-3/spectrum.csv"));
  ASSERT_EQ(ratios.size(), 8u);
  for (const auto& [method, values] : ratios)
    ASSERT_EQ(values.size(), 99u) << method;

  const auto& iterated = ratios.at("sph-iterated");
  // The iterated D1 D1 has a near-zero 2-dx mode ...
  EXPECT_LT(*std::min_element(iterated.begin(), iterated.end()), 1e-3);
  for (unsigned int n = 50; n <= 99; ++n)
  {
    // ... and classical SPH falls far below 1 at high modes ...
    EXPECT_LT(iterated[n - 1], 0.2) << "mode " << n;
    EXPECT_LT(ratios.at("sph-direct")[n - 1], 0.3) << "mode " << n;
    // ... where the projection kinds stay much closer to 1.
    for (const std::string projection : {"cspm", "mfpm", "mfpm-corrected", "mfpm-moment-corrected"})
    {
      EXPECT_GT(ratios.at(projection)[n - 1], 2 * iterated[n - 1]) << projection << ", mode " << n;
      EXPECT_GT(ratios.at(projection)[n - 1], ratios.at("sph-direct")[n - 1])
          << projection << ", mode " << n;
    }
  }
  for (const std::string projection : {"mfpm", "mfpm-corrected", "mfpm-moment-corrected"})
    for (unsigned int n = 1; n <= 5; ++n)
      EXPECT_NEAR(ratios.at(projection)[n - 1], 1.0, 0.01) << projection << ", mode " << n;
  // Linear FEM brackets the exact spectrum: consistent above, lumped below.
  for (unsigned int n = 1; n <= 99; ++n)
  {
    EXPECT_GT(ratios.at("fem-p1")[n - 1], 1.0) << "mode " << n;
    EXPECT_LT(ratios.at("fem-p1-lumped")[n - 1], 1.0) << "mode " << n;
  }
  EXPECT_NE(result.out.find("sph-iterated"), std::string::npos);
  EXPECT_NE(result.out.find("with Re(lambda) < 0"), std::string::npos) << "the summary counts them";
}

TEST_F(ParticleRun, SpectrumSummaryCountsTheNearZeroEnergyModesAndNamesThemSpurious)
{
  // Liu's FPM on 41 particles of the fixed bar, h = 2 dx: two modes at lambda = 0.059 and
  // 0.442 against the exact pi^2, both below a tenth of it (the next, 1.69, is spurious too but
  // not near zero); the linear element has none.
  write_text(work / "fpm.prm", R"(set Output directory = fpm
set Study            = spectrum
set Methods          = fpm, fem
subsection Study spectrum
  set Mode ordering = matched
end
subsection Method fpm
  set Kind                   = fpm
  set Number of particles    = 41
  set Smoothing length ratio = 2
end
subsection Method fem
  set Kind               = fem
  set Number of elements = 40
end
)");
  const RunResult result = sphfem("fpm.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv summary = read_csv(work / "fpm" / "spectrum-summary.csv");
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.rows[0].at("method"), "fpm");
  EXPECT_EQ(summary.number(0, "near_zero"), 2);
  EXPECT_GE(summary.number(0, "spurious"), 2);
  EXPECT_EQ(summary.number(1, "near_zero"), 0);
  const Csv spectrum = read_csv(work / "fpm" / "spectrum.csv");
  unsigned int spurious_near_zero = 0;
  for (std::size_t row = 0; row < spectrum.rows.size(); ++row)
    if (spectrum.rows[row].at("method") == "fpm" && spectrum.number(row, "lambda_re") < 0.5)
    {
      EXPECT_EQ(spectrum.number(row, "spurious"), 1) << spectrum.number(row, "lambda_re");
      ++spurious_near_zero;
    }
  EXPECT_EQ(spurious_near_zero, 2u);
  EXPECT_NE(result.out.find("2 near-zero"), std::string::npos) << result.out;
}

TEST_F(ParticleRun, SingularMomentMatrixStopsTheRunNamingTheParticle)
{
  write_text(work / "too-small.prm", "set Output directory = results\n"
                                     "set Methods = corrected\n"
                                     "subsection Method corrected\n"
                                     "  set Kind = mfpm-corrected\n"
                                     "  set Construction = third-order\n"
                                     "  set Number of particles = 41\n"
                                     "  set Smoothing length ratio = 1.2\n"
                                     "end\n");
  const auto before = snapshot();
  const RunResult result = sphfem("too-small.prm");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  for (const std::string fragment :
       {"sphfem: error: too-small.prm: subsection 'Method corrected': particle 0 at x = 0 with 2 "
        "neighbours",
        "moment matrix singular or ill-conditioned", "'Smoothing length ratio' 1.2",
        "a 'Smoothing length ratio' of 1.55 would do"})
    EXPECT_NE(result.err.find(fragment), std::string::npos) << fragment << " in: " << result.err;
  EXPECT_EQ(snapshot(), before) << "no output, and no NaN spectrum";
}

TEST_F(ParticleRun, ParticleAndFemStaticErrorsSitInOneTable)
{
  write_text(work / "static.prm",
             "set Output directory = results\n"
             "set Study = static\n"
             "set Methods = corrected, fem\n"
             "subsection Static problem\n  set Right condition = neumann\n"
             "  set Right value = -1/pi\nend\n"
             "subsection Method corrected\n  set Kind = mfpm-corrected\n"
             "  set Number of particles = 81\nend\n"
             "subsection Method fem\n  set Kind = fem\n  set Number of elements = 80\nend\n");
  const RunResult result = sphfem("static.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv csv = read_csv(work / "results/static.csv");
  ASSERT_EQ(csv.rows.size(), 2u);
  EXPECT_EQ(csv.rows[0].at("method"), "corrected");
  EXPECT_EQ(csv.number(0, "N"), 81.0);
  EXPECT_LT(csv.number(0, "error_max"), 3 * std::pow(1.0 / 80, 2)) << "of order dx^2";
  EXPECT_EQ(csv.rows[1].at("method"), "fem");
}
} // namespace
} // namespace sphfem::testing

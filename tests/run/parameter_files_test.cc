#include "run_helpers.h"

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace sphfem::testing
{
namespace
{
/// Runs one of the project's parameter files in the test's working directory.
using ParameterFileRun = RunTest;

const double pi = std::acos(-1.0);

TEST_F(ParameterFileRun, SeedFigureTwoShowsSecondOrderForTheCorrectedVariants)
{
  const Csv csv = read_csv(run_parameter_file("seed-figure-2") / "convergence.csv");
  for (const std::string method : {"mfpm-corrected", "mfpm-moment-corrected"})
    for (const std::string case_name : {"dirichlet-dirichlet", "dirichlet-neumann"})
    {
      const auto rows = rows_where(csv, {{"method", method}, {"case", case_name}});
      ASSERT_EQ(rows.size(), 9u) << method << ", " << case_name;
      // The asymptotic range: every doubling from 40 intervals on.
      for (std::size_t k = 3; k < rows.size(); ++k)
        EXPECT_NEAR(csv.number(rows[k], "rate_max"), 2.0, 0.15)
            << method << ", " << case_name << ", N = " << csv.rows[rows[k]].at("N");
    }
}

TEST_F(ParameterFileRun, FemHigherOrderBranchesMatchFormulasSectionSix)
{
  const fs::path output = run_parameter_file("fem-higher-order");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  const auto ratio = [&](const std::string& method, const unsigned int n) {
    const auto rows = rows_where(spectrum, {{"method", method}, {"n", std::to_string(n)}});
    EXPECT_EQ(rows.size(), 1u);
    return spectrum.number(rows.at(0), "omega_ratio");
  };
  // p = 1: closed forms at theta = n pi / 240.
  for (unsigned int n = 1; n <= 239; ++n)
  {
    const double theta = n * pi / 240;
    EXPECT_NEAR(ratio("p1", n),
                std::sqrt(6 * (1 - std::cos(theta)) / (2 + std::cos(theta))) / theta, 1e-10);
    EXPECT_NEAR(ratio("p1-lumped", n), 2 * std::sin(theta / 2) / theta, 1e-10);
  }
  // p = 2: both branches on the dispersion relation, 120 elements.
  for (unsigned int n = 1; n <= 239; ++n)
  {
    const double W2 = std::pow(ratio("p2", n) * n * pi / 120, 2);
    const double m = n <= 120 ? n : 240.0 - n;
    EXPECT_NEAR((3 * W2 * W2 - 104 * W2 + 240) / (W2 * W2 + 16 * W2 + 240), std::cos(m * pi / 120),
                1e-8)
        << n;
  }
  // The reference table at n/N = 0.25 and 0.5 (N = 240 here counts the modes plus one).
  EXPECT_NEAR(ratio("p1", 60), 1.0259, 5e-4);
  EXPECT_NEAR(ratio("p1", 120), 1.1027, 5e-4);
  EXPECT_NEAR(ratio("p2", 60), 1.0038, 5e-4);
  EXPECT_NEAR(ratio("p2", 120), 1.0066, 5e-4);
  EXPECT_NEAR(ratio("p3", 60), 1.0007, 5e-4);
  EXPECT_NEAR(ratio("p3", 120), 1.0263, 5e-4);
  // The acoustic branch of every degree: consistent above, lumped below exact, up to the
  // dense solver's round-off, of order eps lambda_max / lambda_n in omega_n^2.
  for (unsigned int p = 1; p <= 4; ++p)
    for (const std::string mass : {"", "-lumped"})
    {
      const std::string method = "p" + std::to_string(p) + mass;
      double lambda_max = 0.0;
      for (const auto row : rows_where(spectrum, {{"method", method}}))
        lambda_max = std::max(lambda_max, spectrum.number(row, "lambda_re"));
      for (unsigned int n = 1; n <= 240 / p / 2; ++n)
      {
        const double round_off = 100 * 2.2e-16 * lambda_max / std::pow(n * pi, 2);
        if (mass.empty())
          EXPECT_GT(ratio(method, n), 1.0 - round_off) << method << ", mode " << n;
        else
          EXPECT_LT(ratio(method, n), 1.0 + round_off) << method << ", mode " << n;
      }
    }

  // Rate 2p for the two lowest modes, over the finest doubling whose errors stay clear of
  // round-off (1e-11).
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  for (unsigned int p = 1; p <= 4; ++p)
    for (const std::string mass : {"", "-lumped"})
      for (const std::string mode : {"1", "2"})
      {
        const auto rows =
            rows_where(frequencies, {{"method", "p" + std::to_string(p) + mass}, {"mode", mode}});
        ASSERT_EQ(rows.size(), 3u);
        std::size_t k = rows.size() - 1;
        while (k > 1 && frequencies.number(rows[k], "error") < 1e-11)
          --k;
        EXPECT_NEAR(frequencies.number(rows[k], "rate"), 2.0 * p, 0.15)
            << "p" << p << mass << ", mode " << mode;
      }
}

TEST_F(ParameterFileRun, KernelStudyIsSecondOrderWithEveryKernel)
{
  const fs::path output = run_parameter_file("kernel-study");
  const Csv consistency = read_csv(output / "consistency.csv");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  for (const std::string kernel :
       {"cubic-spline", "quintic-spline", "wendland-c2", "wendland-c4", "wendland-c6", "gaussian"})
  {
    // The sweep's column, not the label, selects the rows.
    const auto rows = rows_where(consistency, {{"kernel", kernel}});
    ASSERT_EQ(rows.size(), 5u) << kernel;
    EXPECT_EQ(consistency.rows[rows[0]].at("method"), "proj[kernel=" + kernel + "]");
    for (std::size_t k = 2; k < rows.size(); ++k)
      EXPECT_NEAR(consistency.number(rows[k], "rate_d2_max"), 2.0, 0.15) << kernel;
    EXPECT_NEAR(spectrum.number(rows_where(spectrum, {{"kernel", kernel}, {"n", "1"}}).at(0),
                                "omega_ratio"),
                1.0, 1e-3)
        << kernel;
  }
}

TEST_F(ParameterFileRun, WiderSmoothingLengthLowersTheTopOfTheSpectrum)
{
  const fs::path output = run_parameter_file("smoothing-length-study");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  const Csv consistency = read_csv(output / "consistency.csv");
  double previous_ratio = 2.0, previous_error = 0.0;
  for (const std::string ratio_text : {"1.6", "2", "2.5", "3", "4"})
  {
    const std::string h = "proj[h=" + ratio_text + "]";
    // n/N = 0.9 of 99 modes.
    const double ratio =
        spectrum.number(rows_where(spectrum, {{"method", h}, {"n", "89"}}).at(0), "omega_ratio");
    EXPECT_EQ(
        spectrum.rows[rows_where(spectrum, {{"method", h}}).at(0)].at("smoothing_length_ratio"),
        ratio_text);
    EXPECT_LT(ratio, previous_ratio) << h;
    previous_ratio = ratio;
    const auto rows = rows_where(consistency, {{"method", h}});
    EXPECT_NEAR(consistency.number(rows.back(), "rate_d2_max"), 2.0, 0.15) << h;
    const double error = consistency.number(rows.back(), "error_d2_max");
    EXPECT_GT(error, previous_error) << h << ": the constant grows with h";
    previous_error = error;
    EXPECT_NEAR(
        spectrum.number(rows_where(spectrum, {{"method", h}, {"n", "1"}}).at(0), "omega_ratio"),
        1.0, 1e-3);
  }
}

TEST_F(ParameterFileRun, SeedQuestionVerdictFollowsFromTheSpectra)
{
  const fs::path output = run_parameter_file("seed-question");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  const Csv figures = read_csv(output / "spectrum-summary.csv");
  const Csv verdict = read_csv(output / "verdict.csv");
  const Csv atlas = read_csv(output / "spectrum-atlas.csv");
  ASSERT_EQ(verdict.rows.size(), 2u * 4u * 3u * 3u);

  // The baseline, lumped FE_Q(1) with N = e - 1 modes: omega_h / omega = sin(k h / 2) / (k h / 2)
  // with k = n pi, h = 1 / e, and dt_crit = 2 / omega_max = h / sin(N pi h / 2).
  std::map<std::string, std::pair<double, double>> baseline;
  for (const unsigned int elements : {20u, 40u, 80u})
  {
    const unsigned int N = elements - 1;
    const double h = 1.0 / elements;
    unsigned int within = 0;
    for (unsigned int n = 1; n <= N; ++n)
      within += std::abs(std::sin(n * pi * h / 2) / (n * pi * h / 2) - 1.0) <= 0.01;
    baseline["fe[N=" + std::to_string(elements) + "]"] = {double(within) / N,
                                                          h / std::sin(N * pi * h / 2)};
  }

  unsigned int competitive = 0;
  for (const auto& row : verdict.rows)
  {
    const std::string& label = row.at("method");
    // The swept columns hold the values the label names.
    EXPECT_NE(label.find("h=" + row.at("smoothing_length_ratio") + ";kernel=" + row.at("kernel") +
                         ";N=" + row.at("number_of_particles") + "]"),
              std::string::npos)
        << label;
    // Every number recomputed from the spectrum the verdict is drawn from.
    unsigned int within_1 = 0, within_5 = 0, first_off = 0, known = 0;
    for (const auto r : rows_where(spectrum, {{"method", label}}))
    {
      const double error = std::abs(spectrum.number(r, "omega_ratio") - 1.0);
      const auto n = static_cast<unsigned int>(spectrum.number(r, "n"));
      ++known;
      within_1 += error <= 0.01;
      within_5 += error <= 0.05;
      if (error > 0.01 && (first_off == 0 || n < first_off))
        first_off = n;
    }
    ASSERT_GT(known, 0u) << label;
    const unsigned int N = std::stoul(row.at("N"));
    EXPECT_EQ(known, N) << label << ": a whole spectrum";
    EXPECT_DOUBLE_EQ(std::stod(row.at("within_1pct")), double(within_1) / known) << label;
    EXPECT_DOUBLE_EQ(std::stod(row.at("within_5pct")), double(within_5) / known) << label;
    EXPECT_EQ(row.at("first_mode_off_1pct"), std::to_string(first_off)) << label;

    ASSERT_EQ(row.at("baseline"), "fe[N=" + std::to_string(N + 1) + "]") << label;
    const auto [fe_within, fe_dt] = baseline.at(row.at("baseline"));
    EXPECT_DOUBLE_EQ(std::stod(row.at("baseline_within_1pct")), fe_within) << label;
    EXPECT_NEAR(std::stod(row.at("baseline_dt_crit")), fe_dt, 1e-12 * fe_dt) << label;
    const double dt = figures.number(rows_where(figures, {{"method", label}}).at(0), "dt_crit");
    EXPECT_DOUBLE_EQ(std::stod(row.at("dt_crit_ratio")),
                     dt / std::stod(row.at("baseline_dt_crit")));
    const bool as_accurate = double(within_1) / known >= fe_within;
    const bool as_large_dt = dt >= std::stod(row.at("baseline_dt_crit"));
    EXPECT_EQ(row.at("as_accurate"), as_accurate ? "1" : "0") << label;
    EXPECT_EQ(row.at("as_large_dt_crit"), as_large_dt ? "1" : "0") << label;
    EXPECT_EQ(row.at("competitive"), as_accurate && as_large_dt ? "1" : "0") << label;
    competitive += as_accurate && as_large_dt;
  }
  // What the README states: the particle spectra allow a larger time step than lumped linear
  // FEM on the same nodes, and fewer of their modes are within 1%.
  EXPECT_EQ(competitive, 0u);
  for (const auto& row : verdict.rows)
  {
    EXPECT_GT(std::stod(row.at("dt_crit_ratio")), 1.2) << row.at("method");
    EXPECT_LT(std::stod(row.at("within_1pct")), std::stod(row.at("baseline_within_1pct")))
        << row.at("method");
  }
  EXPECT_NE(read_text(output / "summary.md").find("No configuration is competitive with fe."),
            std::string::npos);

  // The atlas: 18 panels (label x kernel x N), each with the baseline of its N as row -1.
  std::set<std::string> panels;
  for (const auto& row : atlas.rows)
  {
    panels.insert(row.at("panel"));
    if (row.at("row") == "-1")
      EXPECT_EQ(row.at("method").rfind("fe[N=", 0), 0u);
  }
  EXPECT_EQ(panels.size(), 18u);
  for (const std::string panel : {"0", "17"})
    EXPECT_FALSE(rows_where(atlas, {{"panel", panel}, {"row", "-1"}}).empty());
  if (gnuplot_installed())
    for (const std::string image : {"spectrum-atlas.png", "spectrum-atlas-counts.png"})
      EXPECT_TRUE(fs::exists(output / image)) << image;
}

TEST_F(ParameterFileRun, IrregularParticlesKeepSecondOrderOnlyWithTheThirdOrderCorrection)
{
  const fs::path output = run_parameter_file("irregular-particles");
  const Csv consistency = read_csv(output / "consistency.csv");
  const auto last_rate = [&](const Csv& csv, const std::map<std::string, std::string>& where,
                             const std::string& column) {
    return csv.number(rows_where(csv, where).back(), column);
  };
  EXPECT_NEAR(last_rate(consistency, {{"method", "corrected-perturbed"}}, "rate_d2_max"), 2.0,
              0.15);
  EXPECT_NEAR(last_rate(consistency, {{"method", "corrected-graded"}}, "rate_d2_max"), 2.0, 0.15);
  EXPECT_NEAR(last_rate(consistency, {{"method", "mfpm-perturbed"}}, "rate_d2_max"), 1.0, 0.15);
  const Csv convergence = read_csv(output / "convergence.csv");
  for (const std::string case_name : {"dirichlet-dirichlet", "dirichlet-neumann"})
  {
    EXPECT_NEAR(last_rate(convergence, {{"method", "corrected-perturbed"}, {"case", case_name}},
                          "rate_max"),
                2.0, 0.15);
    EXPECT_NEAR(
        last_rate(convergence, {{"method", "corrected-graded"}, {"case", case_name}}, "rate_max"),
        2.0, 0.15);
    EXPECT_NEAR(
        last_rate(convergence, {{"method", "fem-p1-perturbed"}, {"case", case_name}}, "rate_l2"),
        2.0, 0.15);
  }
}
// Cottrell et al.'s headline at equal unknowns (239): from p = 2 on, more of the smooth
// splines' modes lie within 1% of exact than FE_Q(p)'s, and p = 1 is FE_Q(1); the outliers;
// and the lowest frequency's rate 2p.
TEST_F(ParameterFileRun, IgaSpectraSplinesBeatLagrangeElementsAtEqualUnknowns)
{
  const fs::path output = run_parameter_file("iga-spectra");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  const auto within_1pct = [&](const std::string& method) {
    const auto rows = rows_where(summary, {{"method", method}});
    EXPECT_EQ(rows.size(), 1u) << method;
    EXPECT_EQ(summary.rows.at(rows.at(0)).at("N"), "239") << method;
    return summary.number(rows.at(0), "within_1pct");
  };
  EXPECT_DOUBLE_EQ(within_1pct("spline-p1"), within_1pct("fe-q1"));
  for (unsigned int p = 2; p <= 5; ++p)
  {
    const std::string degree = std::to_string(p);
    EXPECT_GT(within_1pct("spline-p" + degree), 1.3 * within_1pct("fe-q" + degree)) << "p = " << p;
  }
  // The outliers at the top of the splines' spectra; FE_Q's optical branches are no outliers,
  // however far they rise.
  const std::map<std::string, std::string> outliers{
      {"spline-p1", "0"}, {"spline-p2", "0"}, {"spline-p3", "2"}, {"spline-p4", "2"},
      {"spline-p5", "4"}, {"fe-q1", "0"},     {"fe-q2", "0"},     {"fe-q3", "0"},
      {"fe-q4", "0"},     {"fe-q5", "0"}};
  for (const auto& [method, count] : outliers)
    EXPECT_EQ(summary.rows.at(rows_where(summary, {{"method", method}}).at(0)).at("outliers"),
              count)
        << method;

  // Rate 2p for the lowest mode, over the finest doubling whose errors stay clear of round-off
  // (1e-11): splines up to p = 4, FE_Q(p) up to 3 (FE_Q(4)'s error is 1e-11 already on 8
  // elements).
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  for (const auto& [kind, highest] :
       std::map<std::string, unsigned int>{{"spline-p", 4}, {"fe-q", 3}})
    for (unsigned int p = 1; p <= highest; ++p)
    {
      const std::string method = kind + std::to_string(p);
      const auto rows = rows_where(frequencies, {{"method", method}, {"mode", "1"}});
      ASSERT_EQ(rows.size(), 3u) << method;
      std::size_t k = rows.size() - 1;
      while (k > 1 && frequencies.number(rows[k], "error") < 1e-11)
        --k;
      EXPECT_NEAR(frequencies.number(rows[k], "rate"), 2.0 * p, 0.15) << method;
    }
}

// Outlier removal on 200 elements: the plain splines' 2, 2 and 4 modes above 1.1 go (their top
// ratios 1.21, 1.57 and 1.98 fall to about 1.03), and dt_crit grows by nearly as much.
TEST_F(ParameterFileRun, IgaOutliersGoAndTheTimeStepGrows)
{
  const fs::path output = run_parameter_file("iga-outliers");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  const auto above = [&](const std::string& method) {
    unsigned int count = 0;
    for (const auto row : rows_where(spectrum, {{"method", method}}))
      count += spectrum.number(row, "omega_ratio") > 1.1;
    return count;
  };
  const auto dt_crit = [&](const std::string& method) {
    return summary.number(rows_where(summary, {{"method", method}}).at(0), "dt_crit");
  };
  const std::map<std::string, std::pair<unsigned int, double>> expected = {
      {"p3", {2, 1.15}}, {"p4", {2, 1.5}}, {"p5", {4, 1.9}}};
  const auto outliers = [&](const std::string& method) {
    return summary.number(rows_where(summary, {{"method", method}}).at(0), "outliers");
  };
  for (const auto& [method, outliers_and_growth] : expected)
  {
    EXPECT_EQ(above(method), outliers_and_growth.first) << method;
    EXPECT_EQ(above(method + "-removed"), 0u) << method;
    // The summary's outliers are those modes.
    EXPECT_EQ(outliers(method), outliers_and_growth.first) << method;
    EXPECT_EQ(outliers(method + "-removed"), 0) << method;
    EXPECT_GT(dt_crit(method + "-removed") / dt_crit(method), outliers_and_growth.second) << method;
  }
  // Lumped mass: lower frequencies throughout, and the removal still raises dt_crit.
  EXPECT_GT(dt_crit("p3-lumped"), dt_crit("p3"));
  EXPECT_GT(dt_crit("p3-lumped-removed") / dt_crit("p3-lumped"), 1.15);
  // The plot circles them.
  EXPECT_NE(read_text(output / "spectrum.gp").find("title \"outliers\""), std::string::npos);
  // The summary reports the time step ratios the file asks for, as the summary CSV has them.
  const std::string report = read_text(output / "summary.md");
  for (const std::string method : {"p3", "p4", "p5", "p3-lumped"})
  {
    std::ostringstream line;
    line << "| dt_crit(" << method << "-removed) / dt_crit(" << method << ") | "
         << std::setprecision(4) << dt_crit(method + "-removed") / dt_crit(method) << " |";
    EXPECT_NE(report.find(line.str()), std::string::npos) << line.str();
  }
}

// Tensor-product splines on the fixed square, 529 unknowns each: more modes within 1% than
// FE_Q(p) of the same degree, and the lowest frequency converging at rate 2p.
TEST_F(ParameterFileRun, IgaMembraneCarriesTheBarsAccuracyToTheSquare)
{
  const fs::path output = run_parameter_file("iga-membrane");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  const auto within_1pct = [&](const std::string& method) {
    const auto rows = rows_where(summary, {{"method", method}});
    EXPECT_EQ(rows.size(), 1u) << method;
    EXPECT_EQ(summary.rows.at(rows.at(0)).at("N"), "529") << method;
    return summary.number(rows.at(0), "within_1pct");
  };
  EXPECT_GT(within_1pct("spline-p2"), 2 * within_1pct("fe-q2"));
  EXPECT_GT(within_1pct("spline-p3"), 2 * within_1pct("fe-q3"));
  EXPECT_GT(within_1pct("spline-p3-removed"), within_1pct("spline-p3"));

  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  for (const auto& [method, p] : std::map<std::string, unsigned int>{
           {"spline-p2", 2}, {"spline-p3", 3}, {"spline-p3-removed", 3}})
  {
    const auto rows = rows_where(frequencies, {{"method", method}, {"mode", "1"}});
    ASSERT_EQ(rows.size(), 3u) << method;
    EXPECT_NEAR(frequencies.number(rows.back(), "rate"), 2.0 * p, 0.15) << method;
  }
}

} // namespace
} // namespace sphfem::testing

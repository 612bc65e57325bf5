#include "run_helpers.h"
#include "vtu_reader.h"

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
  // The mode shapes in ParaView's terms: one vector field per mode, the first the exact
  // S(1, 1) (u_x = sin(pi x) cos(pi y) = -u_y with x and y swapped) at every vertex of the
  // file, with von Mises' stress beside it.
  const std::string vtu = read_text(output / "modes-q2.vtu");
  EXPECT_NE(vtu.find("Name=\"mode_1\" NumberOfComponents=\"3\""), std::string::npos);
  const std::vector<double> points = vtu_array(vtu, ""), mode = vtu_array(vtu, "mode_1"),
                            von_mises = vtu_array(vtu, "mode_1_von_mises");
  ASSERT_EQ(mode.size(), points.size());
  ASSERT_EQ(von_mises.size(), points.size() / 3);
  double product = 0.0, norm_h = 0.0, norm = 0.0;
  for (std::size_t k = 0; 3 * k < points.size(); ++k)
  {
    const double x = points[3 * k], y = points[3 * k + 1];
    const double exact[] = {std::sin(pi * x) * std::cos(pi * y),
                            -std::cos(pi * x) * std::sin(pi * y)};
    for (unsigned int c = 0; c < 2; ++c)
    {
      product += mode[3 * k + c] * exact[c];
      norm_h += mode[3 * k + c] * mode[3 * k + c];
      norm += exact[c] * exact[c];
    }
    EXPECT_EQ(mode[3 * k + 2], 0.0) << "no out-of-plane component";
    EXPECT_GE(von_mises[k], 0.0);
  }
  EXPECT_GT(product * product / (norm_h * norm), 0.9999) << "the MAC with the exact shape";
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
TEST_F(ElasticRun, StaticSolutionFilesHoldTheDisplacementAndItsErrorComponentByComponent)
{
  // The shipped manufactured solution once, FE_Q(2) on an 8 x 8 mesh, its fields written.
  write_text(work / "static.prm",
             read_text(source_dir / "parameter-files/elastic-static.prm") +
                 "set Study = static\nset Methods = q2\nset Output directory = results\n"
                 "subsection Study static\n  set Write solutions = true\nend\n"
                 "subsection Method q2\n  set Number of elements = 8\nend\n");
  const RunResult result = sphfem("-q static.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv table = read_csv(work / "results/static.csv");
  ASSERT_EQ(table.rows.size(), 1u);
  const double error_max = table.number(0, "error_max");
  EXPECT_GT(error_max, 0.0);
  EXPECT_LT(error_max, 1e-3);
  // u_h against the exact (sin(pi x) cos(pi y / 2), x^2 y + sin(pi y)) at every vertex, and
  // the error field is u_h - u of the same component: its largest entry is the table's.
  const std::string vtu = read_text(work / "results/static-q2.vtu");
  const std::vector<double> points = vtu_array(vtu, ""), u = vtu_array(vtu, "u"),
                            error = vtu_array(vtu, "error");
  ASSERT_EQ(u.size(), points.size());
  ASSERT_EQ(error.size(), points.size());
  double largest_error = 0.0;
  for (std::size_t k = 0; 3 * k < points.size(); ++k)
  {
    const double x = points[3 * k], y = points[3 * k + 1];
    const double exact[] = {std::sin(pi * x) * std::cos(pi * y / 2), x * x * y + std::sin(pi * y)};
    for (unsigned int c = 0; c < 2; ++c)
    {
      EXPECT_NEAR(error[3 * k + c], u[3 * k + c] - exact[c], 1e-6) << "vertex " << k;
      largest_error = std::max(largest_error, std::abs(error[3 * k + c]));
    }
  }
  EXPECT_NEAR(largest_error, error_max, 1e-6 * error_max + 1e-7);
  const std::string sheet = read_text(work / "results/static-q2.gp");
  EXPECT_NE(sheet.find("as displacements"), std::string::npos) << "drawn as the deformed body";
  EXPECT_NE(read_text(work / "results/summary.md").find("-div sigma = "), std::string::npos);
}
// The Rayleigh-Lamb strip of elastic-lamb-particles.prm at three resolutions: FE_Q(1) and
// FE_Q(2) converge at rates 2 and 4; the nested sum form on the classical gradient, whose free
// surfaces are truncated sums, converges at a reduced rate between 1 and 2; the non-nested form,
// whose Brookshaw Laplacian imposes no traction at a free surface, moves away from the lowest
// root under refinement; the direct form on MFPM, its surface eliminated by the traction rows,
// converges to it faster than second order at these resolutions and is within 1% at the finest.
TEST_F(ElasticRun, RayleighLambErrorsOfTheParticleFormulations)
{
  std::string file = read_text(source_dir / "parameter-files" / "elastic-lamb-particles.prm");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = file.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    file.replace(at, from.size(), to);
  };
  replace("set Study            = spectrum, frequency-convergence",
          "set Study = frequency-convergence");
  replace("set Resolutions = 12, 24, 48, 96", "set Resolutions = 12, 24, 48");
  replace("set Modes       = 20", "set Modes = 3");
  replace("output/elastic-lamb-particles", "lamb");
  write_text(work / "lamb.prm", file);
  const RunResult result = sphfem("-q lamb.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv frequencies = read_csv(work / "lamb" / "frequency-convergence.csv");
  EXPECT_NEAR(finest_rate(frequencies, "fe-q1", "1"), 2.0, 0.1);
  EXPECT_NEAR(finest_rate(frequencies, "fe-q2", "1"), 4.0, 0.15);
  const double classical_rate = finest_rate(frequencies, "classical", "1");
  EXPECT_GT(classical_rate, 1.0);
  EXPECT_LT(classical_rate, 1.7);
  const auto errors = [&](const std::string& method) {
    std::vector<double> values;
    for (const auto row : rows_where(frequencies, {{"method", method}, {"mode", "1"}}))
      values.push_back(frequencies.number(row, "error"));
    return values;
  };
  for (const std::string method : {"classical", "non-nested"})
  {
    const std::vector<double> error = errors(method);
    ASSERT_EQ(error.size(), 3u) << method;
    for (std::size_t i = 1; i < error.size(); ++i)
      EXPECT_EQ(error[i] > error[i - 1], method == "non-nested") << method << ", resolution " << i;
  }
  EXPECT_GT(errors("non-nested").back(), 0.4);
  const std::vector<double> direct = errors("mfpm-direct");
  ASSERT_EQ(direct.size(), 3u);
  EXPECT_LT(direct[1], direct[0]);
  EXPECT_LT(direct[2], 0.01);
  EXPECT_GT(finest_rate(frequencies, "mfpm-direct", "1"), 2.5);
}

// The dispersion study of a solid, from each configuration's matrices on the periodic box:
// FE_Q(1) along the axis is the 1D consistent element's sqrt(6 (1 - cos t) / ((2 + cos t) t^2))
// on both branches; the nested sum form on the classical gradient is |s(k)| / |k| on both,
// the independent table at h = 1.3 dx; FE_Q(2), whose nodes differ, is listed without Bloch
// waves rather than drawn wrong.
TEST_F(ElasticRun, DispersionOfTheSolidsBranches)
{
  write_text(work / "dispersion.prm",
             "set Dimension = 2\nset Equation = elasticity\nset Output directory = dispersion\n"
             "set Study = dispersion\nset Methods = q1, q2, classical\n"
             "subsection Domain\n  set Boundary = roller\nend\n"
             "subsection Study dispersion\n  set Wave numbers = 20\nend\n"
             "subsection Method q1\n  set Kind = fem\n  set Degree = 1\n"
             "  set Number of elements = 10\nend\n"
             "subsection Method q2\n  set Kind = fem\n  set Degree = 2\n"
             "  set Number of elements = 5\nend\n"
             "subsection Method classical\n  set Kind = sph-classical\n"
             "  set Number of particles = 11\n  set Smoothing length ratio = 1.3\nend\n");
  const RunResult result = sphfem("-q dispersion.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv table = read_csv(work / "dispersion" / "dispersion.csv");
  const auto ratio = [&](const std::string& method, const std::string& branch, const double t) {
    for (const auto row :
         rows_where(table, {{"method", method}, {"direction", "axis"}, {"branch", branch}}))
      if (std::abs(table.number(row, "k_dx") - t) < 1e-12)
        return table.number(row, "omega_ratio");
    ADD_FAILURE() << method << " " << branch << " at " << t;
    return 0.0;
  };
  for (unsigned int j = 1; j <= 20; ++j)
  {
    const double t = pi * j / 20;
    const double consistent = std::sqrt(6 * (1 - std::cos(t)) / ((2 + std::cos(t)) * t * t));
    for (const std::string branch : {"P", "S"})
      EXPECT_NEAR(ratio("q1", branch, t), consistent, 1e-10) << branch << " " << j;
    EXPECT_NEAR(ratio("classical", "P", t), ratio("classical", "S", t), 1e-8) << j;
  }
  const std::vector<std::pair<unsigned int, double>> independent = {
      {2, 0.983}, {5, 0.852}, {10, 0.504}, {15, 0.191}};
  for (const auto& [j, expected] : independent)
    EXPECT_NEAR(ratio("classical", "P", pi * j / 20), expected, 1e-3) << j;
  EXPECT_NEAR(ratio("classical", "P", pi), 0.0, 1e-6);
  EXPECT_TRUE(rows_where(table, {{"method", "q2"}}).empty());
  EXPECT_NE(read_text(work / "dispersion" / "summary.md").find("- q2: its nodes are not all alike"),
            std::string::npos);
}

// The tensile-instability map on a small periodic lattice: the total-Lagrangian forms have no
// negative eigenvalue at any pre-stress; the updated-Lagrangian one goes negative in tension
// where Swegle predicts it (cubic spline, h = 1.2 dx: W'' > 0 at the nearest neighbours) and
// not in compression; without a pre-stress both are the nested form.
TEST_F(ElasticRun, TensileInstabilityMapOfTheUpdatedForm)
{
  const std::string sweep = "  set Sweep = Smoothing length ratio as h: 1.2, 2\n";
  write_text(work / "map.prm",
             "set Dimension = 2\nset Equation = elasticity\nset Output directory = map\n"
             "set Study = stability-map\n"
             "set Methods = total, total-corrected, updated, updated-artificial\n"
             "subsection Domain\n  set Boundary = periodic\nend\n"
             "subsection Study stability-map\n"
             "  set Pre-stresses = -0.01, 0, 0.01\nend\n"
             "subsection Method total\n  set Kind = sph-classical\n"
             "  set Number of particles = 11\n" +
                 sweep +
                 "end\n"
                 "subsection Method total-corrected\n  set Kind = cspm\n"
                 "  set Number of particles = 11\n" +
                 sweep +
                 "end\n"
                 "subsection Method updated\n  set Kind = sph-classical\n"
                 "  set Number of particles = 11\n  set Lagrangian form = updated\n" +
                 sweep +
                 "end\n"
                 "subsection Method updated-artificial\n  set Kind = sph-classical\n"
                 "  set Number of particles = 11\n  set Lagrangian form = updated\n"
                 "  set Artificial stress = 0.3\n" +
                 sweep + "end\n");
  const RunResult result = sphfem("-q map.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv map = read_csv(work / "map" / "stability-map.csv");
  ASSERT_EQ(map.rows.size(), 4u * 2 * 3);
  const auto at = [&](const std::string& method, const std::string& ratio,
                      const std::string& stress) {
    return rows_where(map, {{"method", method}, {"h_over_dx", ratio}, {"sigma0_over_E", stress}})
        .at(0);
  };
  for (const std::string method : {"total", "total-corrected"})
    for (const std::string ratio : {"1.2", "2"})
      for (const std::string stress : {"-0.01", "0", "0.01"})
      {
        const auto row = at(method, ratio, stress);
        EXPECT_EQ(map.number(row, "negative_real"), 0) << method << " " << ratio << " " << stress;
        EXPECT_GT(map.number(row, "lowest_over_exact"), -1e-10) << method;
      }
  EXPECT_GT(map.number(at("updated", "1.2", "0.01"), "negative_real"), 0);
  EXPECT_EQ(map.number(at("updated", "1.2", "0.01"), "swegle_unstable"), 1);
  EXPECT_LT(map.number(at("updated", "1.2", "0.01"), "lowest_over_exact"), 0);
  EXPECT_EQ(map.number(at("updated", "1.2", "-0.01"), "negative_real"), 0);
  EXPECT_EQ(map.number(at("updated", "1.2", "-0.01"), "swegle_unstable"), 0);
  for (const std::string ratio : {"1.2", "2"})
    for (const std::string column : {"negative_real", "near_zero", "lambda_1_error"})
      EXPECT_EQ(map.rows[at("updated", ratio, "0")].at(column),
                map.rows[at("total", ratio, "0")].at(column))
          << ratio << " " << column;
  // Monaghan's artificial stress acts on the tensile part only: it removes most of the
  // negative eigenvalues in tension and leaves compression as it was.
  EXPECT_LT(map.number(at("updated-artificial", "1.2", "0.01"), "negative_real"),
            map.number(at("updated", "1.2", "0.01"), "negative_real") / 2);
  for (const std::string ratio : {"1.2", "2"})
    for (const std::string column : {"negative_real", "near_zero", "lambda_1_error"})
      EXPECT_EQ(map.rows[at("updated-artificial", ratio, "-0.01")].at(column),
                map.rows[at("updated", ratio, "-0.01")].at(column))
          << ratio << " " << column;
  EXPECT_TRUE(fs::exists(work / "map" / "stability-map.gp"));
}
} // namespace
} // namespace sphfem::testing

namespace sphfem::testing
{
namespace
{
TEST_F(ElasticRun, RollerStripCarriesThePWaveExactlyAtCourantOneInCP)
{
  // nu = 1/3: c_P = 2 c_S. One cell across the strip, rollers on its long faces and at x = 0,
  // the end x = L pulled from t = 0: the P wave is the bar's, at c_P (formulas section 10), and
  // lumped FE_Q(1) at dt = dx / c_P carries it to round-off over two periods (4 L / c_P each).
  write_text(work / "strip.prm",
             "set Dimension = 2\nset Equation = elasticity\nset Output directory = results\n"
             "set Study = transient\nset Methods = fem\n"
             "subsection Equation elasticity\n  set Poisson's ratio = 0.333333333333333333\nend\n"
             "subsection Domain\n  set Edge lengths = 1, 0.02\n"
             "  set Boundary = left: roller, right: free, bottom: roller, top: roller\nend\n"
             "subsection Study transient\n  set Time step unit = absolute\n"
             "  set Time step = 0.01\n  set End time = 4\n"
             "  set Stations = 1 0.01; 0.5 0.01; 0.26 0.01\nend\n"
             "subsection Method fem\n  set Kind = fem\n  set Mass matrix = lumped\n"
             "  set Number of elements = 50\nend\n");
  const RunResult result = sphfem("-q strip.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv summary = read_csv(work / "results/transient-summary.csv");
  ASSERT_EQ(summary.rows.size(), 1u);
  EXPECT_EQ(summary.number(0, "steps"), 400);
  EXPECT_NEAR(summary.number(0, "dt") / summary.number(0, "dt_crit"), 1.0, 1e-3);
  EXPECT_LT(summary.number(0, "u_error_max"), 1e-12);
  EXPECT_LT(summary.number(0, "v_error_max"), 1e-12);
  EXPECT_LT(summary.number(0, "stress_error_max"), 50 * 1e-13);
  // The exact column is d'Alembert's with c_P = 2: the end displacement peaks at 2 g L when
  // the wave returns, t = 2 L / c_P = 1.
  const Csv history = read_csv(work / "results/transient.csv");
  double peak = 0.0;
  for (std::size_t r = 0; r < history.rows.size(); ++r)
    if (history.rows[r].at("station") == "1" && std::abs(history.number(r, "t") - 1.0) < 1e-9)
      peak = history.number(r, "u_exact");
  EXPECT_NEAR(peak, 2 * 0.01, 1e-15);
}

TEST_F(ElasticRun, CantileverTipPeriodIsThatOfItsOwnLowestMode)
{
  // The shipped oscillating plate with a coarser reference (its extrapolated frequencies
  // settled to 1e-4 instead of 1e-6).
  write_text(work / "plate.prm",
             read_text(source_dir / "parameter-files/elastic-cantilever.prm") +
                 "subsection Study spectrum\n  set Reference tolerance = 1e-4\nend\n");
  const RunResult result = sphfem("-q plate.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path output = work / "output/elastic-cantilever";
  // The tip released with the first beam mode's velocity profile at V_f = 0.001: its period is
  // 2 pi / omega_1 of the same discretisation to 1e-4.
  const Csv transient = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(transient.rows.size(), 3u);
  for (std::size_t r = 0; r < transient.rows.size(); ++r)
    EXPECT_NEAR(transient.number(r, "period_measured") / transient.number(r, "period_lowest_mode"),
                1.0, 1e-4)
        << transient.rows[r].at("method");
  // The reference: uniform refinement converges at the rate of the clamped corners'
  // singularity (well below 2p = 6), and its extrapolation settles; the thin-plate estimate
  // lies 0.5% above it, the Timoshenko correction within 0.3%.
  const Csv levels = read_csv(output / "spectrum-reference.csv");
  const auto first = rows_where(levels, {{"mode", "1"}});
  ASSERT_GE(first.size(), 4u);
  const double omega_1 = levels.number(first.back(), "omega_extrapolated");
  const double d1 = levels.number(first[first.size() - 3], "omega") -
                    levels.number(first[first.size() - 2], "omega");
  const double d2 =
      levels.number(first[first.size() - 2], "omega") - levels.number(first.back(), "omega");
  EXPECT_NEAR(std::log2(d1 / d2), 1.3, 0.1) << "the singular rate";
  EXPECT_LT(levels.number(first.back(), "change"), 1e-4);
  const double e = 2e6, nu = 0.3975, rho = 1000, length = 0.2, thickness = 0.02;
  const double k = 1.8751 / length;
  const double euler_bernoulli =
      k * k * std::sqrt(e * thickness * thickness / (12 * rho * (1 - nu * nu)));
  EXPECT_NEAR(euler_bernoulli / omega_1, 1.0047, 5e-4);
  EXPECT_NEAR(2 * std::acos(-1.0) / euler_bernoulli, 0.2540, 1e-4) << "T of the issue";
  const std::string report = read_text(output / "summary.md");
  EXPECT_NE(report.find("| Timoshenko |"), std::string::npos);
  // The first mode matches the reference to the discretisation's error: FE_Q(3) best.
  const Csv spectrum = read_csv(output / "spectrum.csv");
  const auto q3 = rows_where(spectrum, {{"method", "q3"}, {"n", "1"}});
  EXPECT_NEAR(spectrum.number(q3.at(0), "omega_ratio"), 1.0, 2e-3);
}
TEST_F(ElasticRun, ParticlePlateTipPeriodIsThatOfItsOwnLowestMode)
{
  // elastic-plate-particles.prm on a lattice of H / 5 (51 x 6 particles, FE_Q(1) on the same
  // nodes, the reference from FE_Q(3) on 15 cells, settled to 1e-4), five periods of the tip.
  write_text(work / "plate.prm",
             read_text(source_dir / "parameter-files/elastic-plate-particles.prm") +
                 "subsection Study spectrum\n  set Reference tolerance = 1e-4\n"
                 "  set Mode shapes = 0\nend\n"
                 "subsection Method q3\n  set Number of elements = 15\nend\n"
                 "subsection Method q1\n  set Number of elements = 50\nend\n"
                 "subsection Method classical\n  set Number of particles = 51\nend\n"
                 "subsection Method corrected\n  set Number of particles = 51\nend\n"
                 "subsection Method hourglass\n  set Number of particles = 51\nend\n"
                 "subsection Method direct\n  set Number of particles = 51\nend\n");
  const RunResult result = sphfem("-q plate.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path output = work / "output/elastic-plate-particles";
  const Csv transient = read_csv(output / "transient-summary.csv");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  ASSERT_EQ(transient.rows.size(), 6u);
  // The transient's period against the reference: 2 pi c_S / omega_1 of the converged FE_Q(3).
  double reference_period = std::nan("");
  for (std::size_t r = 0; r < transient.rows.size(); ++r)
  {
    const std::string method = transient.rows[r].at("method");
    // The direct form's complex eigenvalues: each pair holds a growing solution of u'' = -A u,
    // which the time integration follows.
    if (method == "direct")
    {
      EXPECT_EQ(transient.rows[r].at("stable"), "0");
      EXPECT_NE(read_text(output / "summary.md")
                    .find("direct, average-acceleration: the run grew without bound"),
                std::string::npos);
      continue;
    }
    EXPECT_EQ(transient.rows[r].at("stable"), "1") << method;
    // The tip released with the first beam mode's velocity profile: its period is 2 pi /
    // omega_1 of the same discretisation's own lowest mode to 1e-4.
    const double own = transient.number(r, "period_lowest_mode");
    EXPECT_NEAR(transient.number(r, "period_measured") / own, 1.0, 1e-4) << method;
    // The same omega_1 is the spectrum study's first mode, there against the reference: own
    // period times omega_h / omega is the reference's period, for every configuration.
    const auto first = rows_where(spectrum, {{"method", method}, {"n", "1"}});
    ASSERT_EQ(first.size(), 1u) << method;
    const double period = own * spectrum.number(first[0], "omega_ratio");
    if (std::isnan(reference_period))
      reference_period = period;
    EXPECT_NEAR(period / reference_period, 1.0, 1e-6) << method;
  }
  // 2 pi c_S / omega_1 with the reference's omega_1, c_S = sqrt(mu / rho).
  const Csv levels = read_csv(output / "spectrum-reference.csv");
  const auto mode_1 = rows_where(levels, {{"mode", "1"}});
  const double mu = 2e6 / (2 * (1 + 0.3975)), c_s = std::sqrt(mu / 1000);
  EXPECT_NEAR(reference_period * levels.number(mode_1.back(), "omega_extrapolated") /
                  (2 * std::acos(-1.0) * c_s),
              1.0, 1e-6);
  // The first three bending modes found by their shapes: FE's from above (a conforming
  // element's Rayleigh quotients), the nested forms' among spurious short waves (the third
  // bending mode is not their third), which hourglass control removes.
  const Csv matches = read_csv(output / "spectrum-reference-matches.csv");
  // The direct form has no short waves below them: its bending modes are its first three.
  for (const std::string mode : {"1", "2", "3"})
  {
    const auto row = rows_where(matches, {{"method", "direct"}, {"reference_mode", mode}});
    ASSERT_EQ(row.size(), 1u) << mode;
    EXPECT_EQ(matches.number(row[0], "n"), std::stod(mode));
  }
  for (const std::string method : {"q3", "q1", "classical", "corrected", "hourglass"})
    for (const std::string mode : {"1", "2", "3"})
    {
      const auto row = rows_where(matches, {{"method", method}, {"reference_mode", mode}});
      ASSERT_EQ(row.size(), 1u) << method << " " << mode;
      EXPECT_GT(matches.number(row[0], "mac"), 0.99) << method << " " << mode;
      if (method == "q3" || method == "q1")
      {
        EXPECT_GT(matches.number(row[0], "omega_ratio"), 1.0) << method << " " << mode;
        EXPECT_LT(matches.number(row[0], "omega_ratio"), 1.03) << method << " " << mode;
      }
      if (mode == "3")
      {
        const double n = matches.number(row[0], "n");
        if (method == "classical" || method == "corrected")
          EXPECT_GT(n, 3) << method;
        else
          EXPECT_LE(n, 4) << method;
      }
    }
}

// The particle formulations on the roller square: every one has FE_Q(1)'s 1150 unknowns but the
// truncated direct form, whose 92 tangential components on the faces are eliminated by their
// traction rows; the sum forms (the varied strain energy) are symmetric and positive
// semi-definite, so none has a complex or a negative eigenvalue, truncated or not; with mirror
// ghosts there is no zero-energy mode (the checkerboard needs u_x at k_x dx = pi, which the
// rollers hold), and the mirrored direct form, the lattice symbol at the box's wave vectors, is
// real, positive and without near-zero or spurious modes.
TEST_F(ElasticRun, ParticleFormulationsOnTheRollerSquare)
{
  const fs::path output = run_parameter_file("elastic-particles-roller");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  const auto figure = [&](const std::string& method, const std::string& column) {
    return summary.number(rows_where(summary, {{"method", method}}).at(0), column);
  };
  for (const std::string method :
       {"fe-q1", "classical", "classical-truncated", "difference-truncated", "corrected",
        "corrected-truncated", "non-nested", "direct"})
    EXPECT_EQ(figure(method, "computed"), 1150) << method;
  EXPECT_EQ(figure("direct-truncated", "computed"), 1150 - 4 * 23);
  for (const std::string column : {"complex", "negative_real", "near_zero", "spurious"})
    EXPECT_EQ(figure("direct", column), 0) << column;
  for (const std::string method :
       {"classical", "classical-truncated", "corrected", "corrected-truncated"})
  {
    EXPECT_EQ(figure(method, "complex"), 0) << method;
    EXPECT_EQ(figure(method, "negative_real"), 0) << method;
  }
  for (const std::string method : {"classical", "corrected", "non-nested", "direct"})
    EXPECT_EQ(figure(method, "zero_energy"), 0) << method;
}

// The periodic square: the nested forms' six checkerboard modes (three wave vectors, two
// branches each) have zero energy with or without the correction, and hourglass control and the
// non-nested and the direct forms have none; the summary says so and the VTU holds the shapes
// of the first.
TEST_F(ElasticRun, HourglassModesOfThePeriodicLattice)
{
  const fs::path output = run_parameter_file("elastic-hourglass");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  const auto zero_energy = [&](const std::string& method) {
    return summary.number(rows_where(summary, {{"method", method}}).at(0), "zero_energy");
  };
  EXPECT_EQ(zero_energy("classical"), 6);
  EXPECT_EQ(zero_energy("corrected"), 6);
  for (const std::string method :
       {"fe-q1", "controlled-0.1", "controlled-1", "non-nested", "direct"})
    EXPECT_EQ(zero_energy(method), 0) << method;
  EXPECT_TRUE(fs::exists(output / "modes-classical.vtu"));
}
} // namespace
} // namespace sphfem::testing

#include "run_helpers.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <limits>

namespace sphfem::testing
{
namespace
{
using FemSpectraRun = RunTest;

const double pi = std::acos(-1.0);

TEST_F(FemSpectraRun, SpectrumCsvMatchesClosedForms)
{
  const RunResult result =
      sphfem("'" + (source_dir / "parameter-files/fem-spectra.prm").string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path output = work / "output" / "fem-spectra";

  // The contract: exactly this header, one row per mode per configuration.
  const std::string csv_text = read_text(output / "spectrum.csv");
  EXPECT_EQ(csv_text.substr(0, csv_text.find('\n')),
            "method,n,N,n_over_N,omega_ratio,lambda_re,lambda_im");
  const Csv csv = read_csv(output / "spectrum.csv");

  std::map<std::string, unsigned int> rows_per_method;
  std::map<std::string, double> lambda_max;
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
    lambda_max[csv.rows[row].at("method")] =
        std::max(lambda_max[csv.rows[row].at("method")], csv.number(row, "lambda_re"));
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
  {
    const std::string method = csv.rows[row].at("method");
    ++rows_per_method[method];
    const double n = csv.number(row, "n"), N = csv.number(row, "N");
    const double ratio = csv.number(row, "omega_ratio");
    const double lambda = csv.number(row, "lambda_re");
    EXPECT_EQ(N, 299.0);
    EXPECT_DOUBLE_EQ(csv.number(row, "n_over_N"), n / N);
    EXPECT_EQ(csv.number(row, "lambda_im"), 0.0);
    EXPECT_NEAR(ratio, std::sqrt(lambda) / (n * pi), 1e-14 * ratio)
        << "omega_ratio is sqrt(lambda) / (n pi / L)";

    // Formulas section 6 with theta = n pi / 300 on the 300-element mesh.
    const double theta = n * pi / 300.0;
    if (method == "fem-p1")
      EXPECT_NEAR(ratio, std::sqrt(6 * (1 - std::cos(theta)) / (2 + std::cos(theta))) / theta,
                  1e-10 * ratio);
    else if (method == "fem-p1-lumped")
      EXPECT_NEAR(ratio, 2 * std::sin(theta / 2) / theta, 1e-10 * ratio);
    else if (method == "fem-p2")
    {
      const double h = 1.0 / 150, W2 = lambda * h * h;
      const double m = n <= 150 ? n : 300 - n;
      EXPECT_NEAR((3 * W2 * W2 - 104 * W2 + 240) / (W2 * W2 + 16 * W2 + 240),
                  std::cos(m * pi / 150), 1e-8)
          << "quadratic dispersion relation, mode " << n;
    }
    else
    {
      EXPECT_EQ(method, "fem-p3");
      // Consistent mass bounds frequencies from above, up to the round-off of the dense
      // solver, which is of order eps lambda_max / lambda_n in omega_n^2.
      const double round_off =
          100 * std::numeric_limits<double>::epsilon() * lambda_max.at(method) / lambda;
      EXPECT_GT(ratio, 1.0 - round_off) << "mode " << n;
    }
  }
  EXPECT_EQ(rows_per_method,
            (std::map<std::string, unsigned int>{
                {"fem-p1", 299}, {"fem-p1-lumped", 299}, {"fem-p2", 299}, {"fem-p3", 299}}));

  // Beside it: the parameters used and the run record.
  const std::string parameters = read_text(output / "parameters.prm");
  EXPECT_NE(parameters.find("subsection Method fem-p1-lumped"), std::string::npos);
  const auto record = nlohmann::json::parse(read_text(output / "run.json"));
  EXPECT_FALSE(record["sphfem_version"].get<std::string>().empty());
  EXPECT_FALSE(record["git_revision"].get<std::string>().empty());
  EXPECT_FALSE(record["started"].get<std::string>().empty());
  EXPECT_TRUE(record["wall_time_seconds"].contains("spectrum/fem-p2/eigenvalues"));
  EXPECT_TRUE(record["wall_time_seconds"].contains("spectrum/fem-p2/eigenvalues/matching"));
  ASSERT_FALSE(record["blas_lapack"].empty()) << "the LAPACK in use is named";
  bool lapack = false;
  for (const auto& library : record["blas_lapack"])
    lapack = lapack || library.get<std::string>().find("lapack") != std::string::npos;
  EXPECT_TRUE(lapack) << record["blas_lapack"];
  const auto expected_files =
      gnuplot_installed()
          ? nlohmann::json{"spectrum.csv", "spectrum-summary.csv", "spectrum.gp", "parameters.prm",
                           "spectrum.svg", "spectrum.png",         "summary.md",  "run.json"}
          : nlohmann::json{"spectrum.csv",   "spectrum-summary.csv", "spectrum.gp",
                           "parameters.prm", "summary.md",           "run.json"};
  EXPECT_EQ(record["files"], expected_files);
  EXPECT_NE(result.out.find("fem-p3"), std::string::npos) << "progress names each method";
}

TEST_F(FemSpectraRun, JsonParameterFileGivesTheSameSpectrum)
{
  write_text(work / "bar.prm", "set Output directory = from-prm\n"
                               "set Methods = p2\n"
                               "subsection Bar\n  set Length = 2\n  set Right end = free\nend\n"
                               "subsection Method p2\n  set Kind = fem\n  set Degree = 2\n"
                               "  set Mass matrix = lumped\n  set Number of elements = 12\nend\n");
  write_text(work / "bar.json", R"({"Output directory": "from-json", "Methods": "p2",
    "Bar": {"Length": 2, "Right end": "free"},
    "Method p2": {"Kind": "fem", "Degree": 2, "Mass matrix": "lumped", "Number of elements": 12}})");
  ASSERT_EQ(sphfem("bar.prm").exit_code, 0);
  ASSERT_EQ(sphfem("bar.json").exit_code, 0);
  const std::string from_prm = read_text(work / "from-prm" / "spectrum.csv");
  EXPECT_EQ(from_prm, read_text(work / "from-json" / "spectrum.csv"));
  EXPECT_EQ(read_csv(work / "from-prm" / "spectrum.csv").rows.size(), 24u)
      << "fixed-free: 2 x 12 modes";
}

TEST_F(FemSpectraRun, HighestEigenvalueByTheBoundGivesAStableStepAndSaysSo)
{
  // Lumped FE_Q(1) on the fixed unit square, h = 1 / 30, c = 1: the element bound 4 / h^2
  // gives dt_crit = h exactly; the iteration finds the largest eigenvalue
  // (4 / h^2) (1 - sin^2(pi h) / 3), formulas section 8.
  const auto file = [](const std::string& directory, const std::string& how) {
    return "set Dimension = 2\nset Output directory = " + directory +
           "\nset Methods = q1\n"
           "subsection Domain\n  set Shape = box\n  set Boundary = fixed\nend\n"
           "subsection Study spectrum\n  set Eigen solver = arpack\n  set Number of modes = 6\n"
           "  set Highest eigenvalue = " +
           how +
           "\nend\n"
           "subsection Method q1\n  set Kind = fem\n  set Degree = 1\n  set Mass matrix = lumped\n"
           "  set Number of elements = 30\nend\n";
  };
  write_text(work / "bound.prm", file("bound", "bound"));
  write_text(work / "iteration.prm", file("iteration", "iteration"));
  const RunResult bound_run = sphfem("bound.prm");
  ASSERT_EQ(bound_run.exit_code, 0) << bound_run.err;
  ASSERT_EQ(sphfem("-q iteration.prm").exit_code, 0);
  const double h = 1.0 / 30;
  const Csv bound = read_csv(work / "bound" / "spectrum-summary.csv");
  const Csv iteration = read_csv(work / "iteration" / "spectrum-summary.csv");
  EXPECT_EQ(bound.rows.at(0).at("dt_crit_status"), "lower bound");
  EXPECT_EQ(iteration.rows.at(0).at("dt_crit_status"), "converged");
  EXPECT_NEAR(bound.number(0, "dt_crit") / h, 1.0, 1e-12);
  const double lambda_max = 4 * (1 - std::pow(std::sin(pi * h), 2) / 3) / (h * h);
  EXPECT_NEAR(iteration.number(0, "dt_crit") * std::sqrt(lambda_max) / 2, 1.0, 1e-7);
  EXPECT_NE(bound_run.out.find("dt_crit >= 0.03333"), std::string::npos) << bound_run.out;
  const std::string summary = read_text(work / "bound" / "summary.md");
  EXPECT_NE(summary.find("q1: every eigenvalue is below 3600 (the upper bound, the largest "
                         "element eigenvalue (Irons and Treharne)) and the largest is above 2400"),
            std::string::npos)
      << summary;
  EXPECT_NE(summary.find("| >= 0.03333 |"), std::string::npos) << summary;
  // The modes themselves do not depend on it.
  EXPECT_EQ(read_text(work / "bound" / "spectrum.csv"),
            read_text(work / "iteration" / "spectrum.csv"));
}

TEST_F(FemSpectraRun, StaticStudyWritesErrors)
{
  write_text(work / "static.prm",
             "set Output directory = results\n"
             "set Study = static\n"
             "set Methods = p1\n"
             "subsection Static problem\n  set Load = 6*x + 12*x^2\n"
             "  set Exact solution = 2*x - x^3 - x^4\n"
             "  set Right condition = neumann\n  set Right value = -5\nend\n"
             "subsection Method p1\n  set Kind = fem\n  set Number of elements = 7\nend\n");
  ASSERT_EQ(sphfem("static.prm").exit_code, 0);
  const Csv csv = read_csv(work / "results" / "static.csv");
  EXPECT_EQ(csv.header,
            (std::vector<std::string>{"method", "case", "N", "h", "error_max", "error_l2"}));
  ASSERT_EQ(csv.rows.size(), 1u);
  EXPECT_EQ(csv.rows[0].at("case"), "dirichlet-neumann");
  EXPECT_EQ(csv.number(0, "N"), 8.0);
  EXPECT_LT(csv.number(0, "error_max"), 1e-13) << "linear elements are nodally exact";
  EXPECT_FALSE(fs::exists(work / "results" / "spectrum.csv"));
}

// The spline kind through the studies of the static problem, of the operators and of the
// interior equations, as a user runs them: Galerkin's rates p + 1 in L2 and p in H1, for a
// Dirichlet and a Neumann end, the L2-projected derivatives at the element corners at least at
// p and p - 1, and the quadratics' dispersion relation.
TEST_F(FemSpectraRun, SplinesRunTheStaticConsistencyAndDispersionStudies)
{
  write_text(work / "splines.prm",
             "set Output directory = results\n"
             "set Study = convergence, operator-consistency, dispersion\n"
             "set Methods = spline-p2, spline-p3\n"
             "subsection Study convergence\n  set Resolutions = 8, 16, 32\nend\n"
             "subsection Study operator-consistency\n  set Resolutions = 8, 16, 32\nend\n"
             "subsection Method spline-p2\n  set Kind = bspline\n  set Degree = 2\nend\n"
             "subsection Method spline-p3\n  set Kind = bspline\n  set Degree = 3\nend\n");
  const RunResult result = sphfem("-q splines.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv convergence = read_csv(work / "results" / "convergence.csv");
  const Csv consistency = read_csv(work / "results" / "consistency.csv");
  for (const unsigned int p : {2u, 3u})
  {
    const std::string method = "spline-p" + std::to_string(p);
    for (const std::string case_name : {"dirichlet-dirichlet", "dirichlet-neumann"})
    {
      const auto rows = rows_where(convergence, {{"method", method}, {"case", case_name}});
      ASSERT_EQ(rows.size(), 3u) << method << ", " << case_name;
      EXPECT_NEAR(convergence.number(rows.back(), "rate_l2"), p + 1.0, 0.1) << method;
      EXPECT_NEAR(convergence.number(rows.back(), "rate_h1"), p, 0.1) << method;
    }
    const auto rows = rows_where(consistency, {{"method", method}});
    ASSERT_EQ(rows.size(), 3u) << method;
    EXPECT_GT(consistency.number(rows.back(), "rate_d1_max"), p - 0.1) << method;
    EXPECT_GT(consistency.number(rows.back(), "rate_d2_max"), p - 1.1) << method;
  }
  const Csv dispersion = read_csv(work / "results" / "dispersion.csv");
  const auto rows = rows_where(dispersion, {{"method", "spline-p2"}});
  ASSERT_EQ(rows.size(), 48u);
  for (const auto row : rows)
  {
    const double theta = dispersion.number(row, "k_dx"), c = std::cos(theta);
    EXPECT_NEAR(dispersion.number(row, "omega_ratio"),
                std::sqrt(20.0 * (1.0 - c) * (2.0 + c) / (16.0 + 13.0 * c + c * c)) / theta, 1e-12)
        << "k dx = " << theta;
  }
}
} // namespace
} // namespace sphfem::testing

#include "run_helpers.h"

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>

namespace sphfem::testing
{
namespace
{
const double pi = std::acos(-1.0);

/// Runs one of the membrane parameter files in the test's working directory.
class MembraneRun : public RunTest
{
protected:
  static std::vector<std::size_t> rows_of(const Csv& csv, const std::string& method)
  {
    std::vector<std::size_t> rows;
    for (std::size_t row = 0; row < csv.rows.size(); ++row)
      if (csv.rows[row].at("method") == method)
        rows.push_back(row);
    return rows;
  }

  /// The rate of mode `mode` of `method` between the two finest resolutions.
  static double finest_rate(const Csv& csv, const std::string& method, const unsigned int mode)
  {
    double rate = std::nan("");
    for (const std::size_t row : rows_of(csv, method))
      if (csv.rows[row].at("mode") == std::to_string(mode))
        rate = csv.number(row, "rate");
    return rate;
  }
};

TEST_F(MembraneRun, SquareSpectraBoundTheExactOnesAndConvergeAtTwiceTheDegree)
{
  RunResult result;
  const fs::path output = run_parameter_file("membrane-square", "", &result);
  const Csv spectrum = read_csv(output / "spectrum.csv");
  EXPECT_EQ(spectrum.header,
            (std::vector<std::string>{"method", "n", "N", "n_over_N", "omega_ratio", "lambda_re",
                                      "lambda_im", "mac", "spurious"}));
  for (const std::string method : {"q1", "q2", "q3", "q1-lumped", "q2-spectral"})
  {
    const auto rows = rows_of(spectrum, method);
    ASSERT_EQ(rows.size(), 529u) << method << ": 23 x 23 free DoFs";
    std::set<std::string> numbers;
    for (const std::size_t row : rows)
    {
      if (spectrum.rows[row].at("spurious") == "1")
        continue;
      EXPECT_TRUE(numbers.insert(spectrum.rows[row].at("n")).second) << method;
      // Consistent mass from above, every mode (Rayleigh-Ritz along each edge, and the
      // tensor-sum identity); lumped linear elements from below (2 sin(theta / 2) / theta
      // along each edge); spectral-element quadratics from below in the acoustic range.
      const double ratio = spectrum.number(row, "omega_ratio");
      const std::string n = spectrum.rows[row].at("n");
      if (method == "q1-lumped" || (method == "q2-spectral" && std::stoi(n) <= 50))
        EXPECT_LE(ratio, 1.0 + 1e-12) << method << " mode " << n;
      else if (method != "q2-spectral")
        EXPECT_GE(ratio, 1.0 - 1e-12) << method << " mode " << n;
    }
    // Linear and quadratic elements resolve every mode by shape, the degenerate pairs too.
    if (method != "q3")
      EXPECT_EQ(numbers.size(), 529u) << method;
  }
  // The first modes: (1, 1), then the pair (1, 2), (2, 1) of 5 pi^2.
  for (const std::size_t row : rows_of(spectrum, "q2"))
    if (spectrum.rows[row].at("n") == "2" || spectrum.rows[row].at("n") == "3")
      EXPECT_NEAR(spectrum.number(row, "lambda_re") / (5 * pi * pi), 1.0, 1e-3);

  const Csv convergence = read_csv(output / "frequency-convergence.csv");
  for (unsigned int p = 1; p <= 3; ++p)
    for (const unsigned int mode : {1u, 6u})
      EXPECT_NEAR(finest_rate(convergence, "q" + std::to_string(p), mode), 2.0 * p, 0.15)
          << "q" << p << ", mode " << mode;

  // Mode shapes for ParaView and as pictures, linked from the summary.
  for (const std::string file : {"modes-q1.vtu", "modes-q2-spectral.vtu", "modes-q3.csv"})
    EXPECT_TRUE(fs::exists(output / file)) << file;
  if (gnuplot_installed())
  {
    EXPECT_TRUE(fs::exists(output / "modes-q1.png"));
    EXPECT_NE(read_text(output / "summary.md").find("![modes-q1](modes-q1.svg)"),
              std::string::npos);
  }
  EXPECT_NE(read_text(output / "modes-q1.vtu").find("mode_1"), std::string::npos);
}

TEST_F(MembraneRun, LShapeFirstEigenvalueConvergesAtFourThirdsTheThirdAtTwiceTheDegree)
{
  const fs::path output = run_parameter_file("membrane-l-shape", "");
  const Csv convergence = read_csv(output / "frequency-convergence.csv");
  for (const std::string method : {"q2", "q3"})
    EXPECT_NEAR(finest_rate(convergence, method, 1), 4.0 / 3.0, 0.1) << method;
  for (unsigned int p = 1; p <= 2; ++p)
    EXPECT_NEAR(finest_rate(convergence, "q" + std::to_string(p), 3), 2.0 * p, 0.15) << "q" << p;
  // Only five reference eigenvalues: the sorted spectrum has no ratio beyond them.
  const Csv spectrum = read_csv(output / "spectrum.csv");
  for (const std::size_t row : rows_of(spectrum, "q1"))
    EXPECT_EQ(std::isnan(spectrum.number(row, "omega_ratio")), spectrum.number(row, "n") > 5);
  const std::string summary = read_text(output / "summary.md");
  EXPECT_NE(summary.find("No closed form is known for this domain"), std::string::npos);
  // Every one of the five reference modes is within 1% on the finest meshes, so the unknowns
  // per wavelength a method needs is only bounded from above.
  EXPECT_NE(summary.find("| <= "), std::string::npos);
}

TEST_F(MembraneRun, DiscMatchesTheBesselZeros)
{
  const fs::path output = run_parameter_file("membrane-disc", "");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  // lambda_1 = j_01^2, then the pair j_11^2 (cos and sin of theta).
  const double j01 = 2.404825557695773, j11 = 3.831705970207512;
  for (const std::string method : {"q1", "q2"})
    for (const std::size_t row : rows_of(spectrum, method))
    {
      const std::string n = spectrum.rows[row].at("n");
      if (n == "1")
        EXPECT_NEAR(spectrum.number(row, "lambda_re") / (j01 * j01), 1.0, 2e-2) << method;
      if (n == "2" || n == "3")
      {
        EXPECT_NEAR(spectrum.number(row, "lambda_re") / (j11 * j11), 1.0, 3e-2) << method;
        EXPECT_EQ(spectrum.rows[row].at("spurious"), "0") << method;
        EXPECT_GT(spectrum.number(row, "mac"), 0.99) << method;
      }
    }
  const Csv convergence = read_csv(output / "frequency-convergence.csv");
  EXPECT_NEAR(finest_rate(convergence, "q1", 1), 2.0, 0.1);
  EXPECT_NEAR(finest_rate(convergence, "q2", 1), 4.0, 0.15);
  EXPECT_NEAR(finest_rate(convergence, "q2", 2), 4.0, 0.15);
}

TEST_F(MembraneRun, CubeFindsEveryCopyOfItsRepeatedEigenvalues)
{
  const fs::path output = run_parameter_file("membrane-cube", "");
  const Csv spectrum = read_csv(output / "spectrum.csv");
  for (const std::string method : {"q1", "q2", "q2-spectral"})
  {
    std::set<double> numbers;
    for (const std::size_t row : rows_of(spectrum, method))
    {
      EXPECT_EQ(spectrum.rows[row].at("spurious"), "0") << method;
      numbers.insert(spectrum.number(row, "n"));
    }
    // The 20 lowest: 3, 6 (x3), 9 (x3), 11 (x3), 12, 14 (x6) and 17 pi^2 (x3) hold 20 modes.
    EXPECT_EQ(numbers.size(), 20u) << method;
    EXPECT_EQ(*numbers.rbegin(), 20.0) << method;
  }
  // The highest eigenvalue, for dt_crit, with its method and bound in the summary.
  EXPECT_NE(read_text(output / "summary.md").find("q1: highest eigenvalue"), std::string::npos);
}

TEST_F(MembraneRun, ConfigurationNotInMethodsIsIgnoredWithANotice)
{
  write_text(
      work / "switched-off.prm",
      "set Dimension = 2\nset Output directory = results\nset Methods = q1\n"
      "subsection Method q1\n  set Kind = fem\n  set Number of elements = 4\nend\n"
      "subsection Method q2\n  set Kind = fem\n  set Degree = 2\n  set Frobnicate = 3\nend\n");
  const RunResult result = sphfem("switched-off.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("notice: configuration 'q2' is not in Methods; ignored"),
            std::string::npos)
      << result.out;
  EXPECT_NE(read_text(work / "results/summary.md").find("configuration 'q2' is not in Methods"),
            std::string::npos);
  EXPECT_EQ(read_csv(work / "results/spectrum.csv").rows.size(), 9u);
}

TEST_F(MembraneRun, StaticSolutionsAndTheirErrorsAreWrittenForParaViewAndAsPictures)
{
  write_text(work / "solutions.prm",
             "set Dimension = 2\nset Output directory = results\nset Study = static\n"
             "set Methods = q2\nsubsection Study static\n  set Write solutions = true\nend\n"
             "subsection Method q2\n  set Kind = fem\n  set Degree = 2\n"
             "  set Number of elements = 6\nend\n");
  const RunResult result = sphfem("-q solutions.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string vtu = read_text(work / "results/static-q2.vtu");
  EXPECT_NE(vtu.find("Name=\"u\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"error\""), std::string::npos);
  if (gnuplot_installed())
    EXPECT_TRUE(fs::exists(work / "results/static-q2.png"));
  // The pictures' data: u_h and u_h - u at the 13 x 13 nodes, each scaled to a largest
  // magnitude of 1. The default problem is u = sin(pi x) sin(pi y), whose largest value 1 is
  // at the centre node, so u_h / max |u_h| is u to within the nodal error; the error vanishes
  // on the boundary, where u_h interpolates the Dirichlet data.
  const Csv nodes = read_csv(work / "results/static-q2.csv");
  ASSERT_EQ(nodes.rows.size(), 169u);
  const double max_error = read_csv(work / "results/static.csv").number(0, "error_max");
  double largest_error = 0.0;
  for (std::size_t row = 0; row < nodes.rows.size(); ++row)
  {
    const double x = nodes.number(row, "x"), y = nodes.number(row, "y");
    EXPECT_NEAR(nodes.number(row, "u_scaled"), std::sin(pi * x) * std::sin(pi * y),
                2.0 * max_error);
    largest_error = std::max(largest_error, std::abs(nodes.number(row, "error_scaled")));
    if (x == 0.0 || y == 0.0 || x == 1.0 || y == 1.0)
      EXPECT_EQ(nodes.number(row, "error_scaled"), 0.0) << x << ", " << y;
  }
  EXPECT_DOUBLE_EQ(largest_error, 1.0);
}

TEST_F(MembraneRun, PrintedParametersOfEveryDimensionRunAsTheyAre)
{
  for (const std::string dimension : {"2", "3"})
  {
    const RunResult printed = sphfem("--print-parameters --dimension=" + dimension);
    ASSERT_EQ(printed.exit_code, 0) << printed.err;
    EXPECT_TRUE(std::regex_search(printed.out, std::regex("set Dimension *= " + dimension)));
    for (const std::string entry :
         {"subsection Domain", "set Shape", "set Boundary", "set Exact gradient",
          "set Boundary conditions", "set Number of refinements", "set Mode shapes"})
      EXPECT_NE(printed.out.find(entry), std::string::npos) << dimension << "D: " << entry;
    EXPECT_EQ(printed.out.find("subsection Bar"), std::string::npos) << "1D only";
    // A coarse mesh, so that the printed defaults run in a moment.
    const std::regex elements("set Number of elements *= 100");
    ASSERT_TRUE(std::regex_search(printed.out, elements));
    write_text(work / "printed.prm",
               std::regex_replace(printed.out, elements, "set Number of elements = 3"));
    const RunResult run = sphfem("-q printed.prm");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    fs::remove_all(work / "output");
  }
}
} // namespace
} // namespace sphfem::testing

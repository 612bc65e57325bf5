#include "run_helpers.h"

#include <cmath>
#include <map>
#include <sstream>

namespace sphfem::testing
{
namespace
{
/// The 2D and 3D particle parameter files, run in the test's working directory.
class ParticlesRun : public RunTest
{
protected:
  /// The row of `method` (and `case_name`, and the largest N) in `csv`.
  static std::size_t
  last_row_of(const Csv& csv, const std::string& method, const std::string& case_name = "")
  {
    std::size_t found = csv.rows.size();
    for (std::size_t row = 0; row < csv.rows.size(); ++row)
      if (csv.rows[row].at("method") == method &&
          (case_name.empty() || csv.rows[row].at("case") == case_name))
        found = row;
    EXPECT_LT(found, csv.rows.size()) << method << " " << case_name;
    return found;
  }
};

TEST_F(ParticlesRun, SquareCountsTheNegativeAndComplexEigenvaluesOfEveryKind)
{
  const Csv summary = read_csv(run_parameter_file("particles-square") / "spectrum-summary.csv");
  // Particles and nodes are the same 361 points.
  for (const std::string method :
       {"sph-classical", "sph-brookshaw", "cspm", "fpm", "rkpm", "mfpm", "projection", "fe-q1"})
    EXPECT_EQ(summary.number(last_row_of(summary, method), "N"), 361) << method;
  // The clean ones, and the consistent kinds whose spectra a time integrator cannot use.
  for (const std::string method : {"sph-brookshaw", "cspm", "mfpm", "fe-q1"})
  {
    EXPECT_EQ(summary.number(last_row_of(summary, method), "complex"), 0) << method;
    EXPECT_EQ(summary.number(last_row_of(summary, method), "negative_real"), 0) << method;
  }
  EXPECT_EQ(summary.number(last_row_of(summary, "fpm"), "negative_real"), 3);
  EXPECT_EQ(summary.number(last_row_of(summary, "fpm"), "complex"), 18);
  EXPECT_EQ(summary.number(last_row_of(summary, "projection"), "negative_real"), 87);
  EXPECT_GT(summary.number(last_row_of(summary, "rkpm"), "negative_real"), 0);
}

TEST_F(ParticlesRun, CubeRunsEveryKindOnTheInteriorNodesOfTheMesh)
{
  const Csv summary = read_csv(run_parameter_file("particles-cube") / "spectrum-summary.csv");
  for (const std::string method : {"sph-brookshaw", "cspm", "mfpm", "rkpm", "fe-q1"})
    EXPECT_EQ(summary.number(last_row_of(summary, method), "N"), 729) << method;
  for (const std::string method : {"sph-brookshaw", "cspm", "mfpm", "fe-q1"})
  {
    EXPECT_EQ(summary.number(last_row_of(summary, method), "complex"), 0) << method;
    EXPECT_EQ(summary.number(last_row_of(summary, method), "negative_real"), 0) << method;
  }
  EXPECT_GT(summary.number(last_row_of(summary, "rkpm"), "negative_real"), 0);
}

TEST_F(ParticlesRun, CubeUnderTwoRanksGivesTheSerialSpectra)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  const Csv serial = read_csv(run_parameter_file("particles-cube") / "spectrum-summary.csv");
  fs::remove_all(work / "output");
  // OpenMPI refuses to start as root without these two variables (containers, CI).
  const std::string command =
      "cd '" + work.string() +
      "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np 2 "
      "--oversubscribe '" SPHFEM_EXECUTABLE "' -q '" +
      (source_dir / "parameter-files" / "particles-cube.prm").string() + "' > mpi.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(work / "mpi.txt");
  const Csv parallel = read_csv(work / "output" / "particles-cube" / "spectrum-summary.csv");
  ASSERT_EQ(serial.rows.size(), parallel.rows.size());
  for (std::size_t row = 0; row < serial.rows.size(); ++row)
  {
    const std::string method = serial.rows[row].at("method");
    for (const std::string column : {"N", "complex", "negative_real"})
      EXPECT_EQ(serial.rows[row].at(column), parallel.rows[row].at(column)) << method << column;
    EXPECT_NEAR(parallel.number(row, "omega_max") / serial.number(row, "omega_max"), 1.0, 1e-9)
        << method;
  }
}

TEST_F(ParticlesRun, StaticTwoDimensionalConvergenceHasTheOrderOfEachKind)
{
  const Csv csv = read_csv(run_parameter_file("particles-static-2d") / "convergence.csv");
  for (const std::string case_name : {"dirichlet", "mixed"})
  {
    // Second order, Neumann rows included, for the kinds whose gradient is exact for linear
    // fields at the boundary.
    for (const std::string method : {"cspm", "mfpm", "fe-q1"})
      EXPECT_NEAR(csv.number(last_row_of(csv, method, case_name), "rate_l2"), 2.0, 0.1)
          << method << ", " << case_name;
    EXPECT_NEAR(csv.number(last_row_of(csv, "fpm", case_name), "rate_l2"), 2.0, 0.15) << case_name;
  }
  // Brookshaw: first order with Dirichlet data; its classical gradient is not exact for linear
  // fields at the boundary, so the Neumann rows are inconsistent and the mixed problem does not
  // converge.
  EXPECT_NEAR(csv.number(last_row_of(csv, "sph-brookshaw", "dirichlet"), "rate_l2"), 1.0, 0.1);
  EXPECT_LT(csv.number(last_row_of(csv, "sph-brookshaw", "mixed"), "rate_l2"), 0.1);
  EXPECT_GT(csv.number(last_row_of(csv, "sph-brookshaw", "mixed"), "error_l2"), 0.3);
  // Mirror particles: CSPM and MFPM stay second order; Brookshaw's boundary rows become
  // interior ones, its Dirichlet error falls more than tenfold and the mixed problem converges.
  for (const std::string case_name : {"dirichlet", "mixed"})
  {
    for (const std::string method : {"cspm-mirror", "mfpm-mirror"})
      EXPECT_NEAR(csv.number(last_row_of(csv, method, case_name), "rate_l2"), 2.0, 0.1)
          << method << ", " << case_name;
    EXPECT_LT(csv.number(last_row_of(csv, "sph-brookshaw-mirror", case_name), "error_l2"),
              0.1 * csv.number(last_row_of(csv, "sph-brookshaw", case_name), "error_l2"))
        << case_name;
    EXPECT_GT(csv.number(last_row_of(csv, "sph-brookshaw-mirror", case_name), "rate_l2"), 1.0)
        << case_name;
  }
}
TEST_F(ParticlesRun, FrequencyConvergenceSaysNotFoundForAModeThatIsNotAmongTheComputedOnes)
{
  // At 29 x 29 unknowns ARPACK computes the 42 eigenvalues nearest -pi^2; the projection's
  // negative boundary modes crowd mode 4 out of them.
  write_text(work / "fc.prm", R"(set Dimension        = 2
set Output directory = fc
set Study            = frequency-convergence
set Methods          = projection
subsection Domain
  set Shape        = box
  set Edge lengths = 1
  set Boundary     = fixed
end
subsection Study frequency-convergence
  set Resolutions = 20, 30
  set Modes       = 4
end
subsection Method projection
  set Kind                   = projection
  set Smoothing length ratio = 1.5
  set Taylor order           = 2
  set Projection functions   = W', W''
end
)");
  const RunResult run = sphfem("-q fc.prm");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string summary = read_text(work / "fc" / "summary.md");
  const std::size_t row = summary.find("| projection | 841 | ");
  ASSERT_NE(row, std::string::npos) << summary;
  const std::string line = summary.substr(row, summary.find('\n', row) - row);
  EXPECT_NE(line.find(" | not found | - | "), std::string::npos) << line;
  EXPECT_EQ(summary.find("nan"), std::string::npos) << summary;
}

TEST_F(ParticlesRun, StabilityMapIsTheOneInTheReadme)
{
  const fs::path output = run_parameter_file("particles-stability-map");
  const Csv map = read_csv(output / "stability-map.csv");
  ASSERT_EQ(map.rows.size(), 7u * 3u * 5u * 2u);
  for (std::size_t row = 0; row < map.rows.size(); ++row)
  {
    const auto& point = map.rows[row];
    const std::string where = point.at("method") + ", " + point.at("kernel") +
                              ", h = " + point.at("h_over_dx") + ", " + point.at("boundary");
    ASSERT_NE(point.at("N"), "singular") << where;
    EXPECT_EQ(map.number(row, "N"), 361) << where;
    // Mirror particles give every particle the interior's neighbourhood: the operator is
    // diagonalised by the sines, its spectrum the (real) symbol sampled.
    if (point.at("boundary") == "mirror")
      EXPECT_EQ(map.number(row, "complex"), 0) << where;
    // Brookshaw and MFPM are clean with every kernel at every smoothing length.
    if (point.at("method") == "sph-brookshaw" || point.at("method") == "mfpm")
      for (const std::string count : {"complex", "negative_real", "near_zero"})
        EXPECT_EQ(map.number(row, count), 0) << where << ", " << count;
    // The independent implementation's counts (cubic spline, h = 1.5 dx, truncated).
    if (point.at("kernel") == "cubic-spline" && point.at("h_over_dx") == "1.5" &&
        point.at("boundary") == "truncated")
    {
      if (point.at("method") == "fpm")
      {
        EXPECT_EQ(map.number(row, "negative_real"), 3);
        EXPECT_EQ(map.number(row, "complex"), 18);
      }
      if (point.at("method") == "projection")
        EXPECT_EQ(map.number(row, "negative_real"), 87);
    }
  }
  // Every row of the map in the summary is in the README, as it is.
  const std::string summary = read_text(output / "summary.md");
  const std::string readme = read_text(source_dir / "README.md");
  std::istringstream lines(summary.substr(summary.find("| method | kernel | boundary |")));
  unsigned int n_rows = 0;
  for (std::string line; std::getline(lines, line) && line.rfind("|", 0) == 0;)
  {
    EXPECT_NE(readme.find(line + "\n"), std::string::npos) << "not in README.md: " << line;
    ++n_rows;
  }
  EXPECT_EQ(n_rows, 2u + 7u * 3u * 2u);
}

TEST_F(ParticlesRun, LShapeParticlesAreTheNodesOfTheMeshAndMfpmConvergesAsFastAsTheElement)
{
  const fs::path output = run_parameter_file("particles-l-shape");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  for (const std::string method :
       {"sph-brookshaw", "cspm", "fpm", "rkpm", "mfpm", "projection", "fe-q1"})
    EXPECT_EQ(summary.number(last_row_of(summary, method), "N"), 705) << method;
  for (const std::string count : {"complex", "negative_real", "near_zero"})
  {
    EXPECT_EQ(summary.number(last_row_of(summary, "sph-brookshaw"), count), 0) << count;
    EXPECT_EQ(summary.number(last_row_of(summary, "fe-q1"), count), 0) << count;
  }
  EXPECT_EQ(summary.number(last_row_of(summary, "cspm"), "negative_real"), 0);
  EXPECT_EQ(summary.number(last_row_of(summary, "mfpm"), "negative_real"), 0);
  // The re-entrant corner breaks the lattice's symmetry: a few complex pairs for CSPM and MFPM,
  // many negative eigenvalues for the consistent kinds.
  EXPECT_GT(summary.number(last_row_of(summary, "mfpm"), "complex"), 0);
  for (const std::string method : {"fpm", "rkpm", "projection"})
    EXPECT_GT(summary.number(last_row_of(summary, method), "negative_real"), 0) << method;

  // lambda_1 = 9.6397238440219, singular at the corner: MFPM within 1% at 32 cells per side,
  // converging at FE_Q(1)'s rate (at least 4/3 in lambda), Brookshaw first order at best.
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  std::map<std::string, std::vector<double>> error, rate;
  for (std::size_t row = 0; row < frequencies.rows.size(); ++row)
    if (frequencies.number(row, "mode") == 1)
    {
      error[frequencies.rows[row].at("method")].push_back(frequencies.number(row, "error"));
      rate[frequencies.rows[row].at("method")].push_back(frequencies.number(row, "rate"));
    }
  EXPECT_LT(error.at("mfpm").back(), 0.01);
  EXPECT_GT(rate.at("mfpm").back(), 4.0 / 3.0);
  EXPECT_GT(rate.at("fe-q1").back(), 4.0 / 3.0);
  EXPECT_LT(rate.at("sph-brookshaw").back(), 1.0);
  // The consistent kinds' lowest eigenvalue is negative: 100% error in the sorted ordering.
  for (const std::string method : {"fpm", "rkpm", "projection"})
    EXPECT_EQ(error.at(method).back(), 1.0) << method;
}

TEST_F(ParticlesRun, DiscParticlesAreTheNodesOfTheCurvedMesh)
{
  const fs::path output = run_parameter_file("particles-disc");
  const Csv summary = read_csv(output / "spectrum-summary.csv");
  for (const std::string method :
       {"sph-brookshaw", "cspm", "fpm", "rkpm", "mfpm", "projection", "fe-q1"})
    EXPECT_EQ(summary.number(last_row_of(summary, method), "N"), 1249) << method;
  for (const std::string method : {"sph-brookshaw", "cspm", "fe-q1"})
    for (const std::string count : {"complex", "negative_real", "near_zero"})
      EXPECT_EQ(summary.number(last_row_of(summary, method), count), 0) << method << count;
  const Csv frequencies = read_csv(output / "frequency-convergence.csv");
  std::map<std::string, double> error;
  for (std::size_t row = 0; row < frequencies.rows.size(); ++row)
    if (frequencies.number(row, "mode") == 1)
      error[frequencies.rows[row].at("method")] = frequencies.number(row, "error");
  // j_01 = 2.404825557695773, matched by shape: CSPM and MFPM as close as FE_Q(1).
  EXPECT_LT(error.at("cspm"), 0.002);
  EXPECT_LT(error.at("mfpm"), 0.002);
  EXPECT_LT(error.at("fe-q1"), 0.002);
  EXPECT_GT(error.at("sph-brookshaw"), 0.05);
}

} // namespace
} // namespace sphfem::testing

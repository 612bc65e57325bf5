#include "run_helpers.h"

#include <cmath>
#include <functional>

namespace sphfem::testing
{
namespace
{
using MpiRun = RunTest;

/// Every field of two CSV files equal, numbers to `relative` or, where `absolute(row)` says
/// that the row's quantities are only determined to round-off, to that.
void expect_same_csv(const fs::path& serial,
                     const fs::path& parallel,
                     const double relative,
                     const std::function<double(const Csv&, std::size_t)>& absolute,
                     const std::function<bool(const Csv&, std::size_t)>& compared = nullptr)
{
  const Csv a = read_csv(serial), b = read_csv(parallel);
  ASSERT_EQ(a.header, b.header);
  ASSERT_EQ(a.rows.size(), b.rows.size()) << serial.filename();
  for (std::size_t row = 0; row < a.rows.size(); ++row)
    for (const auto& column : a.header)
    {
      if (compared && !compared(a, row))
        continue;
      const std::string& x = a.rows[row].at(column);
      const std::string& y = b.rows[row].at(column);
      char* end = nullptr;
      const double u = std::strtod(x.c_str(), &end);
      if (x.empty() || *end != '\0')
      {
        EXPECT_EQ(x, y) << serial.filename() << " row " << row << ", " << column;
        continue;
      }
      const double v = std::stod(y);
      EXPECT_LE(std::abs(u - v), std::max(relative * std::abs(u), absolute(a, row)))
          << serial.filename() << " row " << row << ", " << column << ": " << x << " against " << y;
    }
}

TEST_F(MpiRun, TwoRanksGiveTheSerialResults)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  const auto file = [](const std::string& directory) {
    return "set Output directory = " + directory +
           "\n"
           "set Study = spectrum, static\n"
           "set Methods = fem, corrected, classical\n"
           "subsection Study spectrum\n  set Eigen solver = arpack\n  set Number of modes = "
           "12\nend\n"
           "subsection Static problem\n  set Right condition = neumann\n  set Right value = "
           "-1/pi\nend\n"
           "subsection Method fem\n  set Kind = fem\n  set Degree = 2\n  set Number of elements = "
           "600\nend\n"
           "subsection Method corrected\n  set Kind = mfpm-corrected\n  set Number of particles = "
           "1201\nend\n"
           "subsection Method classical\n  set Kind = sph-classical\n  set Second derivative = "
           "direct\n"
           "  set Number of particles = 1201\nend\n";
  };
  write_text(work / "serial.prm", file("serial"));
  write_text(work / "parallel.prm", file("parallel"));
  ASSERT_EQ(sphfem("-q serial.prm").exit_code, 0);

  // OpenMPI refuses to start as root without these two variables (containers, CI).
  const std::string command = "cd '" + work.string() +
                              "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                              "mpirun -np 2 --oversubscribe '" SPHFEM_EXECUTABLE
                              "' parallel.prm > mpi.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(work / "mpi.txt");
  const std::string printed = read_text(work / "mpi.txt");
  EXPECT_EQ(printed.find("[spectrum 1/3"), printed.rfind("[spectrum 1/3"))
      << "only rank 0 prints:\n"
      << printed;

  // Eigenvalues and frequency ratios agree to 1e-9 relative. The exception is classical SPH's
  // zero-energy modes (below a tenth of their exact frequency), whose eigenvalues are zero to
  // the round-off eps ||A|| of any backward-stable solver: those agree to 100 eps lambda_max.
  const Csv figures = read_csv(work / "serial/spectrum-summary.csv");
  std::map<std::string, double> lambda_max;
  for (std::size_t row = 0; row < figures.rows.size(); ++row)
    lambda_max[figures.rows[row].at("method")] = std::pow(figures.number(row, "omega_max"), 2);
  expect_same_csv(work / "serial/spectrum.csv", work / "parallel/spectrum.csv", 1e-9,
                  [&](const Csv& csv, std::size_t row) {
                    return csv.number(row, "omega_ratio") < 0.1
                               ? 100 * 2.2e-16 * lambda_max.at(csv.rows[row].at("method"))
                               : 0.0;
                  });
  expect_same_csv(work / "serial/spectrum-summary.csv", work / "parallel/spectrum-summary.csv",
                  1e-9, [](const Csv&, std::size_t) { return 0.0; });
  // The static errors also carry the round-off of two direct solvers, UMFPACK and MUMPS:
  // eps cond(K) max|u|, about 2e-16 x 6e5 x 0.1 = 1e-11 for these systems (the nodal error
  // of FE_Q(2) is that small). Classical SPH's system, with its zero-energy modes, has a
  // condition number near 1e11 and a solution fixed only to about 1e-8: it is not compared.
  expect_same_csv(
      work / "serial/static.csv", work / "parallel/static.csv", 1e-9,
      [](const Csv&, std::size_t) { return 1e-10; },
      [](const Csv& csv, std::size_t row) { return csv.rows[row].at("method") != "classical"; });
}
TEST_F(MpiRun, TwoRanksGiveTheSerialEigenvaluesOfTheCube)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // membrane-cube.prm as it is: under mpirun its meshes are distributed over the ranks.
  const std::string file = (source_dir / "parameter-files/membrane-cube.prm").string();
  ASSERT_EQ(sphfem("-q '" + file + "'").exit_code, 0);
  fs::rename(work / "output/membrane-cube", work / "serial");
  const std::string command = "cd '" + work.string() +
                              "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                              "mpirun -np 2 --oversubscribe '" SPHFEM_EXECUTABLE "' -q '" +
                              file + "' > mpi.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(work / "mpi.txt");
  const fs::path parallel = work / "output/membrane-cube";
  // The same modes, numbered by shape, to 1e-9; MAC values to the same round-off.
  expect_same_csv(work / "serial/spectrum.csv", parallel / "spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t) { return 1e-12; });
  // One VTU piece per rank and the record that joins them.
  for (const std::string file_name : {"modes-q1-0.vtu", "modes-q1-1.vtu", "modes-q1.pvtu"})
    EXPECT_TRUE(fs::exists(parallel / file_name)) << file_name;
}
} // namespace
} // namespace sphfem::testing

#include "run_helpers.h"

#include <cmath>
#include <functional>

namespace sphfem::testing
{
namespace
{
class MpiRun : public RunTest
{
protected:
  /// sphfem `arguments` under mpirun -np 2 in the test's directory; `out` holds what every
  /// rank and mpirun printed.
  RunResult on_two_ranks(const std::string& arguments) const
  {
    // Open MPI refuses to start as root without these two variables (containers, CI).
    const std::string command = "cd '" + work.string() +
                                "' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                                "mpirun -np 2 --oversubscribe '" SPHFEM_EXECUTABLE "' " +
                                arguments + " > mpi.txt 2>&1";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(work / "mpi.txt"), ""};
  }

  /// Empty if `run` succeeded, otherwise what it printed.
  static std::string failure_of(const RunResult& run)
  {
    return run.exit_code == 0 ? "" : "mpirun failed:\n" + run.out;
  }

  /// `file` run by one process into `serial` and on two ranks into `parallel`, both in the
  /// test's directory: empty, or what went wrong.
  std::string run_serial_and_on_two_ranks(const std::string& file,
                                          const std::string& serial,
                                          const std::string& parallel) const
  {
    write_text(work / "serial.prm", file + "set Output directory = " + serial + "\n");
    write_text(work / "parallel.prm", file + "set Output directory = " + parallel + "\n");
    if (sphfem("-q serial.prm").exit_code != 0)
      return "the serial run failed: " + read_text(work / "stderr.txt");
    return failure_of(on_two_ranks("-q parallel.prm"));
  }

  /// parameter-files/`name`.prm as it is, by one process into serial/ and on two ranks into
  /// output/`name`: empty, or what went wrong.
  std::string run_shipped_serial_and_on_two_ranks(const std::string& name) const
  {
    const std::string file = (source_dir / ("parameter-files/" + name + ".prm")).string();
    if (sphfem("-q '" + file + "'").exit_code != 0)
      return "the serial run failed: " + read_text(work / "stderr.txt");
    fs::rename(work / "output" / name, work / "serial");
    return failure_of(on_two_ranks("-q '" + file + "'"));
  }
};

/// Every field of two CSV files equal, numbers to `relative` or, where `absolute(row, column)` says
/// that the row's quantities are only determined to round-off, to that.
void expect_same_csv(
    const fs::path& serial,
    const fs::path& parallel,
    const double relative,
    const std::function<double(const Csv&, std::size_t, const std::string&)>& absolute,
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
      if (std::isnan(u) && std::isnan(v))
        continue;
      EXPECT_LE(std::abs(u - v), std::max(relative * std::abs(u), absolute(a, row, column)))
          << serial.filename() << " row " << row << ", " << column << ": " << x << " against " << y;
    }
}

/// Eigenvalues to 1e-9 relative, except where any backward-stable solver fixes them only to
/// its round-off eps ||A||: the zero-energy modes (below a tenth of their exact frequency), to
/// 100 eps lambda_max, and a complex pair a +- i b that two nearly equal real eigenvalues
/// form in either run: its b = sqrt(delta) moves by at most min(d / (2 b), sqrt(d)) when the
/// round-off moves delta by d = 100 eps lambda_max |lambda|, b the larger of the two runs' (a
/// pair real in one run may be complex in the other: a multiple eigenvalue of the cube).
void expect_same_spectra(const fs::path& serial, const fs::path& parallel)
{
  const Csv figures = read_csv(serial / "spectrum-summary.csv");
  std::map<std::string, double> lambda_max;
  for (std::size_t row = 0; row < figures.rows.size(); ++row)
    lambda_max[figures.rows[row].at("method")] = std::pow(figures.number(row, "omega_max"), 2);
  const Csv other = read_csv(parallel / "spectrum.csv");
  expect_same_csv(
      serial / "spectrum.csv", parallel / "spectrum.csv", 1e-9,
      [&](const Csv& csv, std::size_t row, const std::string& column) {
        const double round_off = 100 * 2.2e-16 * lambda_max.at(csv.rows[row].at("method"));
        const double re = csv.number(row, "lambda_re"), im = csv.number(row, "lambda_im");
        double allowed = 0.0;
        if (csv.number(row, "omega_ratio") < 0.1)
          allowed = round_off;
        const double b = row < other.rows.size()
                             ? std::max(std::abs(im), std::abs(other.number(row, "lambda_im")))
                             : std::abs(im);
        if (b != 0.0 && (column == "lambda_re" || column == "lambda_im"))
        {
          const double moved = round_off * std::hypot(re, im);
          allowed = std::max(allowed, std::min(moved / (2 * b), std::sqrt(moved)));
        }
        return allowed;
      });
  expect_same_csv(serial / "spectrum-summary.csv", parallel / "spectrum-summary.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 0.0; });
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

  ASSERT_EQ(failure_of(on_two_ranks("parallel.prm")), "");
  const std::string printed = read_text(work / "mpi.txt");
  EXPECT_EQ(printed.find("[spectrum 1/3"), printed.rfind("[spectrum 1/3"))
      << "only rank 0 prints:\n"
      << printed;

  expect_same_spectra(work / "serial", work / "parallel");
  // The static errors also carry the round-off of two direct solvers, UMFPACK and MUMPS:
  // eps cond(K) max|u|, about 2e-16 x 6e5 x 0.1 = 1e-11 for these systems (the nodal error
  // of FE_Q(2) is that small). Classical SPH's system, with its zero-energy modes, has a
  // condition number near 1e11 and a solution fixed only to about 1e-8: it is not compared.
  expect_same_csv(
      work / "serial/static.csv", work / "parallel/static.csv", 1e-9,
      [](const Csv&, std::size_t, const std::string&) { return 1e-10; },
      [](const Csv& csv, std::size_t row) { return csv.rows[row].at("method") != "classical"; });
}

// Particles in 2D under MPI: each rank assembles the rows of the particles in its cells of
// the distributed background mesh (a free-face elimination, mirror images and a perturbed
// set among them), and the eigen and static solves are distributed (PARPACK, MUMPS).
TEST_F(MpiRun, TwoRanksGiveTheSerialResultsOfParticlesIn2D)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  const std::string domain = "set Dimension = 2\n"
                             "subsection Domain\n"
                             "  set Edge lengths = 1, 0.75\n"
                             "  set Boundary = left: fixed, right: free, bottom: fixed, top: free\n"
                             "end\n";
  // A configuration of 41 particles along the first edge.
  const auto method = [](const std::string& label, const std::string& kind,
                         const std::string& entry = "") {
    return "subsection Method " + label + "\n  set Kind = " + kind + "\n" +
           (entry.empty() ? "" : "  set " + entry + "\n") + "  set Number of particles = 41\nend\n";
  };
  const std::string solved =
      domain +
      "set Study = spectrum, static\n"
      "set Methods = cspm, mfpm-mirror, corrected\n"
      "subsection Static problem\n"
      "  set Load                = 2*pi^2*T*sin(pi*x)*sin(pi*y)\n"
      "  set Exact solution      = sin(pi*x)*sin(pi*y)\n"
      "  set Exact gradient      = pi*cos(pi*x)*sin(pi*y); pi*sin(pi*x)*cos(pi*y)\n"
      "  set Boundary conditions = left: dirichlet, right: neumann, bottom: dirichlet, top: "
      "neumann\n"
      "end\n"
      "subsection Study spectrum\n  set Eigen solver = arpack\n  set Number of modes = "
      "12\nend\n" +
      method("cspm", "cspm") + method("mfpm-mirror", "mfpm", "Boundary treatment = mirror") +
      method("corrected", "mfpm-corrected", "Particle distribution = perturbed");
  ASSERT_EQ(run_serial_and_on_two_ranks(solved, "serial", "parallel"), "");
  expect_same_spectra(work / "serial", work / "parallel");
  // The static errors to 1e-9, or to the round-off of two direct solvers, UMFPACK and MUMPS.
  expect_same_csv(work / "serial/static.csv", work / "parallel/static.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });

  // The Laplacians that are divergences of gradients, whose rows reach two supports, with
  // their zero-energy modes (every eigenvalue, dense).
  const std::string iterated = domain +
                               "set Study = spectrum\n"
                               "set Methods = classical, rkpm-linear\n"
                               "subsection Study spectrum\n  set Eigen solver = dense\nend\n" +
                               method("classical", "sph-classical") +
                               method("rkpm-linear", "rkpm", "Basis = linear");
  ASSERT_EQ(run_serial_and_on_two_ranks(iterated, "iterated-serial", "iterated-parallel"), "");
  expect_same_spectra(work / "iterated-serial", work / "iterated-parallel");

  // Nine particles along an edge, h = 4 dx: the background mesh is one cell, one rank owns
  // every particle and the other none, and both take part in every collective step.
  const std::string small =
      domain + "set Study = spectrum, static\n"
               "set Methods = cspm\n"
               "subsection Study spectrum\n  set Eigen solver = dense\nend\n"
               "subsection Method cspm\n  set Kind = cspm\n  set Smoothing length ratio = 4\n"
               "  set Number of particles = 9\nend\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(small, "small-serial", "small-parallel"), "");
  expect_same_spectra(work / "small-serial", work / "small-parallel");
  expect_same_csv(work / "small-serial/static.csv", work / "small-parallel/static.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
}

// A moment matrix singular at a particle of one rank stops every rank with the serial run's
// message and advice (found on the whole set), exit code 2, nothing written.
TEST_F(MpiRun, TwoRanksShareTheConfigurationsOfASweepWholeAndGiveTheSerialResults)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // Three small particle spectra (dense) and a finite element one (ARPACK, its highest mode
  // and its mode shapes as VTU), each built and solved whole on one rank (the fourth on rank 1),
  // gathered on every rank.
  const std::string file =
      "set Dimension = 2\nset Methods = mfpm, q1\n"
      "subsection Study spectrum\n  set Mode shapes = 2\nend\n"
      "subsection Method mfpm\n  set Kind = mfpm\n  set Number of particles = 11\n"
      "  set Sweep = Smoothing length ratio as h: 1.6, 2, 2.5\nend\n"
      "subsection Method q1\n  set Kind = fem\n  set Degree = 1\n"
      "  set Number of elements = 60\nend\n";
  write_text(work / "serial.prm", file + "set Output directory = serial\n");
  write_text(work / "parallel.prm", file + "set Output directory = parallel\n");
  ASSERT_EQ(sphfem("-q serial.prm").exit_code, 0);
  const RunResult parallel = on_two_ranks("parallel.prm");
  ASSERT_EQ(parallel.exit_code, 0) << parallel.out;
  EXPECT_NE(parallel.out.find("spectrum: whole configurations on the 2 ranks in turn, each "
                              "built and solved on one"),
            std::string::npos)
      << parallel.out;
  // Progress in configuration order, each line once.
  std::size_t position = 0;
  for (const std::string label : {"mfpm[h=1.6]", "mfpm[h=2]", "mfpm[h=2.5]", "q1 ("})
  {
    const std::size_t found = parallel.out.find("] " + label, position);
    ASSERT_NE(found, std::string::npos) << label << "\n" << parallel.out;
    EXPECT_EQ(parallel.out.find("] " + label, found + 1), std::string::npos) << label;
    position = found;
  }
  expect_same_spectra(work / "serial", work / "parallel");
  expect_same_csv(work / "serial" / "spectrum-summary.csv",
                  work / "parallel" / "spectrum-summary.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 0.0; });
  // The mode shapes of the configuration computed on rank 1, whole.
  EXPECT_EQ(read_text(work / "parallel" / "modes-q1.vtu"),
            read_text(work / "serial" / "modes-q1.vtu"));
  EXPECT_FALSE(fs::exists(work / "parallel" / "modes-q1.pvtu"));
  // run.json times the stages of configurations computed on either rank.
  const std::string run_json = read_text(work / "parallel" / "run.json");
  for (const std::string stage : {"spectrum/mfpm[h=1.6]/assemble", "spectrum/mfpm[h=2]/assemble",
                                  "spectrum/q1/eigenvalues/highest mode"})
    EXPECT_NE(run_json.find("\"" + stage + "\""), std::string::npos) << stage;
}

TEST_F(MpiRun, ASingularConfigurationOnTheSecondRankStopsEveryRankOrIsSkipped)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // The second configuration, computed on rank 1, has a singular moment matrix (h = 0.8 dx).
  const std::string file = "set Dimension = 2\nset Output directory = results\nset Methods = fpm\n"
                           "subsection Method fpm\n  set Kind = fpm\n"
                           "  set Number of particles = 11\n"
                           "  set Sweep = Smoothing length ratio as h: 2, 0.8\nend\n";
  write_text(work / "stop.prm", file);
  const RunResult stopped = on_two_ranks("-q stop.prm");
  EXPECT_EQ(stopped.exit_code, 2) << stopped.out;
  EXPECT_NE(stopped.out.find("fpm[h=0.8]"), std::string::npos) << stopped.out;
  EXPECT_NE(stopped.out.find("moment matrix singular"), std::string::npos) << stopped.out;
  EXPECT_FALSE(fs::exists(work / "results"));
  write_text(work / "skip.prm", file + "set Skip invalid combinations = true\n");
  const RunResult skipped = on_two_ranks("-q skip.prm");
  ASSERT_EQ(skipped.exit_code, 0) << skipped.out;
  const Csv summary = read_csv(work / "results" / "spectrum-summary.csv");
  ASSERT_EQ(summary.rows.size(), 1u);
  EXPECT_EQ(summary.rows[0].at("method"), "fpm[h=2]");
  EXPECT_NE(read_text(work / "results" / "summary.md").find("| fpm[h=0.8] | "), std::string::npos);
}

TEST_F(MpiRun, TwoRanksReportASingularMomentMatrixAsTheSerialRunDoes)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  write_text(work / "input.prm", "set Dimension = 2\nset Output directory = results\n"
                                 "set Methods = fpm\nsubsection Method fpm\n  set Kind = fpm\n"
                                 "  set Smoothing length ratio = 0.8\n"
                                 "  set Number of particles = 41\nend\n");
  const RunResult serial = sphfem("-q input.prm");
  ASSERT_EQ(serial.exit_code, 2);
  ASSERT_NE(serial.err.find("a 'Smoothing length ratio' of 1.05 would do"), std::string::npos)
      << serial.err;
  const RunResult parallel = on_two_ranks("-q input.prm");
  EXPECT_EQ(parallel.exit_code, 2) << parallel.out;
  EXPECT_NE(parallel.out.find(serial.err.substr(0, serial.err.find('\n'))), std::string::npos)
      << parallel.out;
  EXPECT_FALSE(fs::exists(work / "results"));
}

// parameter-files/particles-cube.prm as it is, every particle kind of it distributed.
TEST_F(MpiRun, TwoRanksGiveTheSerialSpectraOfTheParticleCube)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  ASSERT_EQ(run_shipped_serial_and_on_two_ranks("particles-cube"), "");
  expect_same_spectra(work / "serial", work / "output/particles-cube");
}

TEST_F(MpiRun, TwoRanksGiveTheSerialEigenvaluesOfTheCube)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // membrane-cube.prm as it is: under mpirun its meshes are distributed over the ranks.
  ASSERT_EQ(run_shipped_serial_and_on_two_ranks("membrane-cube"), "");
  const fs::path parallel = work / "output/membrane-cube";
  // The same modes, numbered by shape, to 1e-9; MAC values to the same round-off.
  expect_same_csv(work / "serial/spectrum.csv", parallel / "spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
  // One VTU piece per rank and the record that joins them.
  for (const std::string file_name : {"modes-q1-0.vtu", "modes-q1-1.vtu", "modes-q1.pvtu"})
    EXPECT_TRUE(fs::exists(parallel / file_name)) << file_name;
}

TEST_F(MpiRun, TwoRanksGiveTheSerialElasticSpectraOfTheRollerCube)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // elastic-roller-cube.prm's spectrum: FESystem(FE_Q(p), 3) on a p4est mesh, rollers by
  // their normal components, the same modes and branches to 1e-9.
  const std::string file =
      read_text(source_dir / "parameter-files/elastic-roller-cube.prm") + "set Study = spectrum\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(file, "serial", "parallel"), "");
  expect_same_csv(work / "serial/spectrum.csv", work / "parallel/spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
}

TEST_F(MpiRun, TwoRanksGiveTheSerialSpectraOfElasticParticles)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // Every rank assembles the whole particle problem and the solver shares its rows: the
  // roller square's lowest modes for the nested forms (mirrored, corrected, with hourglass
  // control, updated Lagrangian about a pre-stress, its Jaumann rate), the non-nested one and
  // the direct one, mirrored and cut with traction rows, and the roller cube's, as the serial
  // run finds them.
  const std::string particles = "  set Number of particles = 13\n  set Smoothing length ratio = "
                                "1.3\n  set Boundary treatment = mirror\n";
  const std::string spectrum = "set Study = spectrum\nsubsection Domain\n  set Boundary = "
                               "roller\nend\nsubsection Study spectrum\n  set Eigen solver = "
                               "arpack\n  set Number of modes = 12\n  set Mode shapes = 0\nend\n";
  const std::string square =
      "set Dimension = 2\nset Equation = elasticity\n" + spectrum +
      "set Methods = classical, corrected, hourglass, non-nested, direct, direct-cut\n"
      "subsection Method classical\n  set Kind = sph-classical\n" +
      particles + "end\n" + "subsection Method corrected\n  set Kind = cspm\n" + particles +
      "end\n" + "subsection Method hourglass\n  set Kind = sph-classical\n" + particles +
      "  set Hourglass control = 0.1\nend\n" +
      "subsection Method non-nested\n  set Kind = sph-brookshaw\n  set Number of particles = "
      "13\n  set Smoothing length ratio = 1.3\n  set Elastic form = non-nested\nend\n"
      "subsection Method direct\n  set Kind = mfpm\n" +
      particles + "  set Elastic form = direct\nend\n" +
      "subsection Method direct-cut\n  set Kind = mfpm\n  set Number of particles = 13\n"
      "  set Smoothing length ratio = 1.3\n  set Elastic form = direct\nend\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(square, "serial", "parallel"), "");
  expect_same_csv(work / "serial/spectrum.csv", work / "parallel/spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
  const std::string prestressed =
      "set Dimension = 2\nset Equation = elasticity\n" + spectrum +
      "subsection Equation elasticity\n  set Pre-stress = 0.001, 0, 0\nend\n"
      "set Methods = total, updated, jaumann\n"
      "subsection Method total\n  set Kind = sph-classical\n" +
      particles + "end\n" + "subsection Method updated\n  set Kind = sph-classical\n" + particles +
      "  set Lagrangian form = updated\nend\n" +
      "subsection Method jaumann\n  set Kind = sph-classical\n" + particles +
      "  set Lagrangian form = updated\n  set Stress rate = jaumann\nend\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(prestressed, "serial-prestressed", "parallel-prestressed"),
            "");
  expect_same_csv(work / "serial-prestressed/spectrum.csv",
                  work / "parallel-prestressed/spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
  const std::string cube = "set Dimension = 3\nset Equation = elasticity\n" + spectrum +
                           "set Methods = classical\nsubsection Method classical\n  set Kind = "
                           "sph-classical\n  set Number of particles = 7\n  set Smoothing "
                           "length ratio = 1.3\n  set Boundary treatment = mirror\nend\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(cube, "serial-cube", "parallel-cube"), "");
  expect_same_csv(work / "serial-cube/spectrum.csv", work / "parallel-cube/spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
}

TEST_F(MpiRun, TwoRanksGiveTheSerialLambModesOfThePeriodicStrip)
{
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no mpirun";
  // elastic-lamb-strip.prm's FE_Q(2) strip: its periodic faces matched across the ranks of a
  // p4est mesh (add_periodicity), its two translations skipped, its lowest Lamb modes the
  // serial ones.
  const std::string file = read_text(source_dir / "parameter-files/elastic-lamb-strip.prm") +
                           "set Study = spectrum\nset Methods = q2\n"
                           "subsection Study spectrum\n  set Eigen solver = arpack\n"
                           "  set Number of modes = 12\n  set Mode shapes = 0\nend\n";
  ASSERT_EQ(run_serial_and_on_two_ranks(file, "serial", "parallel"), "");
  const Csv spectrum = read_csv(work / "parallel/spectrum.csv");
  ASSERT_EQ(spectrum.rows.size(), 12u);
  EXPECT_EQ(spectrum.rows[0].at("branch"), "A0");
  expect_same_csv(work / "serial/spectrum.csv", work / "parallel/spectrum.csv", 1e-9,
                  [](const Csv&, std::size_t, const std::string&) { return 1e-12; });
}
} // namespace
} // namespace sphfem::testing

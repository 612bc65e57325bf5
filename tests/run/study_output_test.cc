#include "run_helpers.h"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <set>
#include <thread>

namespace sphfem::testing
{
namespace
{
using StudyOutputRun = RunTest;

/// Runs sphfem with `arguments` in `work` (its output in stdout.txt and stderr.txt there) and
/// sends it SIGINT once `progress` is on its standard output: mid-run on any machine, however
/// fast. Its exit code, or -1 if it did not exit or never showed the progress line.
int interrupted_run(const fs::path& work,
                    const std::vector<std::string>& arguments,
                    const std::string& progress)
{
  const pid_t pid = fork();
  if (pid < 0)
    return -1;
  if (pid == 0)
  {
    if (chdir(work.c_str()) != 0)
      _exit(99);
    freopen("stdout.txt", "w", stdout);
    freopen("stderr.txt", "w", stderr);
    std::vector<char*> argv{const_cast<char*>(SPHFEM_EXECUTABLE)};
    for (const auto& argument : arguments)
      argv.push_back(const_cast<char*>(argument.c_str()));
    argv.push_back(nullptr);
    execv(SPHFEM_EXECUTABLE, argv.data());
    _exit(98);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (read_text(work / "stdout.txt").find(progress) == std::string::npos &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool seen = read_text(work / "stdout.txt").find(progress) != std::string::npos;
  if (!seen)
    ADD_FAILURE() << "no '" << progress << "' within two minutes";
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return seen && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(StudyOutputRun, PlotsAreValidSvgAndPng)
{
  if (!gnuplot_installed())
    GTEST_SKIP() << "gnuplot is not installed: plots are not rendered";
  const RunResult result =
      sphfem("-q '" + (source_dir / "parameter-files/seed-figure-3.prm").string() + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const fs::path output = work / "output/seed-figure-3";

  boost::property_tree::ptree svg;
  ASSERT_NO_THROW(boost::property_tree::read_xml((output / "spectrum.svg").string(), svg));
  EXPECT_EQ(svg.count("svg"), 1u) << "the root element is <svg>";
  EXPECT_NE(read_text(output / "spectrum.svg").find("sph-iterated"), std::string::npos)
      << "the legend";

  const std::string png = read_text(output / "spectrum.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  const auto big_endian = [&](std::size_t at) {
    return (std::uint32_t(std::uint8_t(png[at])) << 24) |
           (std::uint32_t(std::uint8_t(png[at + 1])) << 16) |
           (std::uint32_t(std::uint8_t(png[at + 2])) << 8) |
           std::uint32_t(std::uint8_t(png[at + 3]));
  };
  EXPECT_EQ(big_endian(16), 960u) << "width";
  EXPECT_EQ(big_endian(20), 600u) << "height";

  // summary.md links what was rendered; the script stays for restyling.
  const std::string summary = read_text(output / "summary.md");
  EXPECT_NE(summary.find("![spectrum](spectrum.svg)"), std::string::npos);
  EXPECT_NE(summary.find("| sph-iterated | 99 |"), std::string::npos);
  EXPECT_NE(read_text(output / "spectrum.gp").find("set output 'spectrum.png'"), std::string::npos);
}

TEST_F(StudyOutputRun, MatchedOrderingNamesSpuriousModes)
{
  write_text(
      work / "matched.prm",
      "set Output directory = results\n"
      "set Methods = sph, fem\n"
      "subsection Study spectrum\n  set Mode ordering = matched\nend\n"
      "subsection Method sph\n  set Kind = sph-classical\n  set Number of particles = 41\nend\n"
      "subsection Method fem\n  set Kind = fem\n  set Number of elements = 40\nend\n");
  const RunResult result = sphfem("matched.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv csv = read_csv(work / "results/spectrum.csv");
  EXPECT_EQ(csv.header, (std::vector<std::string>{"method", "n", "N", "n_over_N", "omega_ratio",
                                                  "lambda_re", "lambda_im", "mac", "spurious"}));
  std::map<std::string, std::set<std::string>> physical_numbers;
  std::map<std::string, unsigned int> spurious;
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
  {
    const std::string method = csv.rows[row].at("method");
    if (csv.rows[row].at("spurious") == "1")
      ++spurious[method];
    else
      EXPECT_TRUE(physical_numbers[method].insert(csv.rows[row].at("n")).second)
          << method << " row " << row;
    // Zero-energy modes are spurious whatever their shape.
    if (csv.number(row, "omega_ratio") < 0.1)
      EXPECT_EQ(csv.rows[row].at("spurious"), "1") << method << " row " << row;
  }
  EXPECT_EQ(spurious["fem"], 0u);
  EXPECT_EQ(physical_numbers["fem"].size(), 39u);
  EXPECT_GE(spurious["sph"], 10u);
  EXPECT_NE(result.out.find("spurious"), std::string::npos);
  const Csv figures = read_csv(work / "results/spectrum-summary.csv");
  EXPECT_EQ(figures.rows[0].at("spurious"), std::to_string(spurious["sph"]));
  EXPECT_NEAR(figures.number(1, "dt_crit"), 2.0 / figures.number(1, "omega_max"), 1e-15);
}

TEST_F(StudyOutputRun, InterruptLeavesNoPartialResults)
{
  // Four dense spectra of 1500 particles: seconds of work.
  std::string text = "set Output directory = results\nset Methods = a, b, c, d\n";
  for (const std::string label : {"a", "b", "c", "d"})
    text += "subsection Method " + label +
            "\n  set Kind = sph-classical\n  set Number of particles = 1500\nend\n";
  write_text(work / "long.prm", text);
  // Interrupted after the first configuration's progress line, with three more to go.
  EXPECT_EQ(interrupted_run(work, {"long.prm"}, "[spectrum 1/4"), 130)
      << read_text(work / "stderr.txt");
  EXPECT_NE(read_text(work / "stderr.txt").find("interrupted; nothing written"), std::string::npos);
  EXPECT_FALSE(fs::exists(work / "results")) << "no directory, no CSV";
}

// Several files in one process: each gets its own output, plots included (the gnuplot
// processes kept between files draw in each one's directory), a refused file is reported with
// its name and the next one still runs, and the exit code is the worst of them.
TEST_F(StudyOutputRun, BatchRunsEveryFileAndExitsWithTheWorstCode)
{
  const std::string tiny = "set Methods = p1\nsubsection Method p1\n  set Kind = fem\n"
                           "  set Number of elements = 10\nend\n";
  write_text(work / "a.prm", "set Output directory = out-a\n" + tiny);
  write_text(work / "b.prm", "set Output directory = out-b\nset Methods = p1\n"
                             "subsection Method p1\n  set Kind = cspm\n"
                             "  set Smoothing length ratio = 1e308\nend\n");
  write_text(work / "c.prm", "set Output directory = out-c\n" + tiny);
  const RunResult result = sphfem("--quiet a.prm b.prm c.prm");
  EXPECT_EQ(result.exit_code, 2) << result.err;
  EXPECT_NE(result.err.find("sphfem: error: b.prm: subsection 'Method p1': entry 'Smoothing "
                            "length ratio'"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.out.find("sphfem: 3 files: 2 complete, refused b.prm"), std::string::npos)
      << result.out;
  EXPECT_FALSE(fs::exists(work / "out-b"));
  for (const std::string directory : {"out-a", "out-c"})
  {
    EXPECT_EQ(read_csv(work / directory / "spectrum.csv").rows.size(), 9u) << directory;
    if (gnuplot_installed())
      EXPECT_GT(fs::file_size(work / directory / "spectrum.png"), 0u) << directory;
  }
  EXPECT_EQ(read_csv(work / "out-a/spectrum.csv").rows, read_csv(work / "out-c/spectrum.csv").rows);
  const RunResult printing = sphfem("--print-parameters a.prm c.prm");
  EXPECT_EQ(printing.exit_code, 2);
  EXPECT_NE(printing.err.find("--print-parameters takes one parameter file"), std::string::npos);
}

// An interrupt in a batch ends it: the files done are complete, the one running is absent,
// and the message says which is which.
TEST_F(StudyOutputRun, InterruptedBatchKeepsTheFilesDone)
{
  write_text(work / "quick.prm", "set Output directory = quick\nset Methods = p1\n"
                                 "subsection Method p1\n  set Kind = fem\nend\n");
  std::string text = "set Output directory = long\nset Methods = a, b, c, d\n";
  for (const std::string label : {"a", "b", "c", "d"})
    text += "subsection Method " + label +
            "\n  set Kind = sph-classical\n  set Number of particles = 1500\nend\n";
  write_text(work / "long.prm", text);
  EXPECT_EQ(interrupted_run(work, {"quick.prm", "long.prm", "quick.prm"}, "[spectrum 1/4"), 130)
      << read_text(work / "stderr.txt");
  EXPECT_NE(read_text(work / "stderr.txt")
                .find("interrupted in long.prm, nothing of it written; complete: quick.prm; "
                      "not run: quick.prm"),
            std::string::npos)
      << read_text(work / "stderr.txt");
  EXPECT_TRUE(fs::exists(work / "quick/summary.md"));
  EXPECT_FALSE(fs::exists(work / "long"));
}

// So does an interrupt in a sweep of whole runs: the runs done are complete, the one running
// and the sweep's own summary absent.
TEST_F(StudyOutputRun, InterruptedSweepOfRunsKeepsTheRunsDone)
{
  std::string text = "set Output directory = long\nset Methods = a, b, c, d\n"
                     "subsection Study spectrum\n  set Sweep = Eigen solver: arpack, dense\nend\n";
  for (const std::string label : {"a", "b", "c", "d"})
    text +=
        "subsection Method " + label + "\n  set Kind = fem\n  set Number of elements = 1500\nend\n";
  write_text(work / "long.prm", text);
  EXPECT_EQ(interrupted_run(work, {"long.prm"}, "run 2/2"), 130) << read_text(work / "stderr.txt");
  EXPECT_NE(read_text(work / "stderr.txt")
                .find("(in run 'eigen-solver=dense' of a sweep: runs complete: "
                      "eigen-solver=arpack; not run: none)"),
            std::string::npos)
      << read_text(work / "stderr.txt");
  EXPECT_TRUE(fs::exists(work / "long/eigen-solver=arpack/summary.md"));
  EXPECT_FALSE(fs::exists(work / "long/eigen-solver=dense"));
  EXPECT_FALSE(fs::exists(work / "long/summary.md"));
}

TEST_F(StudyOutputRun, StudyEntriesAreChecked)
{
  write_text(work / "decreasing.prm",
             "set Methods = p1\nset Study = convergence\n"
             "subsection Study convergence\n  set Resolutions = 10, 40, 20\nend\n"
             "subsection Method p1\n  set Kind = fem\nend\n");
  RunResult result = sphfem("decreasing.prm");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(
      result.err.find(
          "decreasing.prm: subsection 'Study convergence': entry 'Resolutions' = '10, 40, 20' must "
          "increase strictly"),
      std::string::npos)
      << result.err;

  write_text(work / "derivative.prm",
             "set Methods = p1\nset Study = convergence\n"
             "subsection Static problem\n  set Load = 2\n  set Exact solution = x*(1-x)\nend\n"
             "subsection Study convergence\n  set Cases = dirichlet-neumann\nend\n"
             "subsection Method p1\n  set Kind = fem\nend\n");
  result = sphfem("derivative.prm");
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(
      result.err.find("case dirichlet-neumann: entry 'Static problem/Exact derivative' is not the "
                      "derivative of 'Static problem/Exact solution'"),
      std::string::npos)
      << result.err;
  EXPECT_FALSE(fs::exists(work / "output"));
}
} // namespace
} // namespace sphfem::testing

namespace sphfem::testing
{
namespace
{
using PartialSpectrumRun = RunTest;

const double pi = std::acos(-1.0);

/// omega_h / omega of mode n of linear elements, consistent mass, n_e elements (formulas 6).
double linear_ratio(const double n, const double n_elements)
{
  const double theta = n * pi / n_elements;
  return std::sqrt(6 * (1 - std::cos(theta)) / (2 + std::cos(theta))) / theta;
}

TEST_F(PartialSpectrumRun, ArpackGivesTheLowestModesAndDtCritOfALargeBar)
{
  write_text(work / "large.prm",
             "set Output directory = results\n"
             "set Methods = fem, corrected\n"
             "subsection Study spectrum\n  set Eigen solver = arpack\n"
             "  set Number of modes = 12\nend\n"
             "subsection Method fem\n  set Kind = fem\n  set Number of elements = 20000\nend\n"
             "subsection Method corrected\n  set Kind = mfpm-corrected\n"
             "  set Number of particles = 20001\nend\n");
  const RunResult result = sphfem("large.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("12 of 19999 modes"), std::string::npos) << result.out;
  const Csv csv = read_csv(work / "results/spectrum.csv");
  ASSERT_EQ(csv.rows.size(), 24u) << "modes not computed are absent";
  for (std::size_t row = 0; row < 12; ++row)
  {
    EXPECT_EQ(csv.rows[row].at("method"), "fem");
    EXPECT_EQ(csv.number(row, "N"), 19999.0) << "N is still the number of modes";
    // A stiffness matrix of 20000 elements fixes lambda_n only to eps lambda_max, 1e-7 lambda_1.
    const double round_off = 2.2e-16 * 12 * std::pow(20000.0, 2) / std::pow((row + 1) * pi, 2);
    EXPECT_NEAR(csv.number(row, "omega_ratio"), linear_ratio(row + 1, 20000),
                std::max(1e-9, round_off));
    EXPECT_NEAR(csv.number(row + 12, "omega_ratio"), 1.0, 1e-6)
        << "the corrected particles' low modes";
  }
  const Csv figures = read_csv(work / "results/spectrum-summary.csv");
  EXPECT_EQ(figures.rows[0].at("computed"), "12");
  // omega_max of the consistent linear mesh: c sqrt(6 (1 - cos theta) / (2 + cos theta)) / h at
  // theta = 19999 pi / 20000.
  EXPECT_NEAR(figures.number(0, "omega_max") / (linear_ratio(19999, 20000) * 19999 * pi), 1.0,
              1e-7);
  EXPECT_NEAR(figures.number(0, "dt_crit"), 2 / figures.number(0, "omega_max"), 1e-18);
  // run.json splits the eigenvalue stage into its parts, which fit within it.
  const auto times =
      nlohmann::json::parse(read_text(work / "results/run.json"))["wall_time_seconds"];
  for (const std::string label : {"fem", "corrected"})
  {
    const std::string stage = "spectrum/" + label + "/eigenvalues";
    ASSERT_TRUE(times.contains(stage)) << times;
    double parts = 0.0;
    for (const std::string part :
         {"factorisation", "lowest modes", "probes", "reruns", "matching", "highest mode"})
    {
      ASSERT_TRUE(times.contains(stage + "/" + part)) << stage << "/" << part;
      EXPECT_GE(times[stage + "/" + part].get<double>(), 0.0);
      parts += times[stage + "/" + part].get<double>();
    }
    EXPECT_LE(parts, times[stage].get<double>() * (1 + 1e-6)) << stage;
    EXPECT_GT(parts, 0.5 * times[stage].get<double>()) << stage << ": most of it is accounted for";
  }
}

TEST_F(PartialSpectrumRun, ModesNearATargetFrequencyAreNumberedByTheirShapes)
{
  write_text(work / "target.prm",
             "set Output directory = results\n"
             "set Methods = fem\n"
             "subsection Study spectrum\n  set Eigen solver = arpack\n"
             "  set Mode ordering = matched\n  set Number of modes = 6\n"
             "  set Target frequency = 1000\nend\n"
             "subsection Method fem\n  set Kind = fem\n  set Number of elements = 5000\nend\n");
  const RunResult result = sphfem("target.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv csv = read_csv(work / "results/spectrum.csv");
  ASSERT_EQ(csv.rows.size(), 6u);
  for (std::size_t row = 0; row < 6; ++row)
  {
    const double n = csv.number(row, "n");
    // Around omega = 1000 = n pi: the modes near n = 318.
    EXPECT_NEAR(n, 1000 / pi, 5.0);
    EXPECT_EQ(csv.rows[row].at("spurious"), "0");
    EXPECT_NEAR(csv.number(row, "omega_ratio"), linear_ratio(n, 5000), 1e-9) << "mode " << n;
  }

  write_text(work / "sorted.prm", "set Output directory = results2\nset Methods = fem\n"
                                  "subsection Study spectrum\n  set Eigen solver = arpack\n"
                                  "  set Target frequency = 1000\nend\n"
                                  "subsection Method fem\n  set Kind = fem\nend\n");
  const RunResult refused = sphfem("sorted.prm");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("'Target frequency' = 1000 needs 'Mode ordering = matched'"),
            std::string::npos)
      << refused.err;
}
} // namespace
} // namespace sphfem::testing

namespace sphfem::testing
{
namespace
{
using BenchmarkRun = RunTest;

TEST_F(BenchmarkRun, QuickRunWritesEveryBenchmark)
{
  // Not a timing test: the benchmark program runs and reports every benchmark it promises.
  const std::string command = "cd '" + work.string() +
                              "' && '" SPHFEM_BENCH_EXECUTABLE
                              "' --quick --output quick.csv > out.txt 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_text(work / "out.txt");
  const Csv csv = read_csv(work / "quick.csv");
  EXPECT_EQ(csv.header,
            (std::vector<std::string>{"benchmark", "method", "N", "seconds", "per_unit", "ratio"}));
  std::map<std::string, std::set<std::string>> methods;
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
    methods[csv.rows[row].at("benchmark")].insert(csv.rows[row].at("method"));
  for (const std::string benchmark :
       {"assembly", "assembly exponent", "dense spectrum", "arpack lowest 20", "convergence sweep",
        "central difference steps", "assembly splines", "sweep"})
    EXPECT_FALSE(methods[benchmark].empty()) << benchmark;
  EXPECT_EQ(methods["assembly"].size(), 8u) << "every particle kind";
  EXPECT_EQ(methods["convergence sweep"].size(), 10u) << "every method kind";
  EXPECT_EQ(methods["assembly splines"].size(), 3u) << "1D, 2D and 3D";
  EXPECT_EQ(methods["sweep"].size(), 2u) << "the computation alone and with the plots";
  EXPECT_NE(read_text(work / "out.txt").find("ratio"), std::string::npos);
}
} // namespace
} // namespace sphfem::testing

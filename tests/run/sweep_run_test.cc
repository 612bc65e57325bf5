#include "run_helpers.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace sphfem::testing
{
namespace
{
class SweepRun : public RunTest
{
};

const std::string bar_spectra = "set Study = spectrum, operator-consistency\n"
                                "subsection Study operator-consistency\n"
                                "  set Resolutions = 21, 41\n"
                                "end\n";

TEST_F(SweepRun, ExpandsIntoTheConfigurationsWrittenOutByHand)
{
  write_text(work / "swept.prm",
             "set Output directory = swept\nset Methods = proj, fe\n" + bar_spectra +
                 "subsection Method proj\n  set Kind = mfpm-corrected\n"
                 "  set Number of particles = 21\n"
                 "  set Sweep = Smoothing length ratio as h: 2, 3; Kernel: cubic-spline, "
                 "wendland-c2\nend\n"
                 "subsection Method fe\n  set Kind = fem\n  set Number of elements = 20\nend\n");
  std::string by_hand = "set Output directory = by-hand\nset Methods = a, b, c, d, fe\n" +
                        bar_spectra +
                        "subsection Method fe\n  set Kind = fem\n  set Number of elements = 20\n"
                        "end\n";
  const std::vector<std::pair<std::string, std::string>> written = {
      {"2", "cubic-spline"}, {"2", "wendland-c2"}, {"3", "cubic-spline"}, {"3", "wendland-c2"}};
  for (std::size_t c = 0; c < written.size(); ++c)
    by_hand += "subsection Method " + std::string(1, 'a' + c) +
               "\n  set Kind = mfpm-corrected\n  set Number of particles = 21\n"
               "  set Smoothing length ratio = " +
               written[c].first + "\n  set Kernel = " + written[c].second + "\nend\n";
  write_text(work / "by-hand.prm", by_hand);
  const RunResult swept = sphfem("swept.prm");
  ASSERT_EQ(swept.exit_code, 0) << swept.err;
  EXPECT_NE(swept.out.find("5 method configurations"), std::string::npos) << swept.out;
  ASSERT_EQ(sphfem("-q by-hand.prm").exit_code, 0);

  for (const std::string table : {"spectrum.csv", "consistency.csv", "spectrum-summary.csv"})
  {
    const Csv sweep = read_csv(work / "swept" / table);
    const Csv hand = read_csv(work / "by-hand" / table);
    ASSERT_EQ(sweep.rows.size(), hand.rows.size()) << table;
    ASSERT_GE(sweep.header.size(), 3u);
    EXPECT_EQ(sweep.header[1], "smoothing_length_ratio") << table;
    EXPECT_EQ(sweep.header[2], "kernel") << table;
    for (std::size_t c = 0; c < written.size(); ++c)
    {
      const std::string label = "proj[h=" + written[c].first + ";kernel=" + written[c].second + "]";
      const auto sweep_rows = rows_where(sweep, {{"method", label}});
      const auto hand_rows = rows_where(hand, {{"method", std::string(1, 'a' + c)}});
      ASSERT_EQ(sweep_rows.size(), hand_rows.size()) << table << " " << label;
      ASSERT_FALSE(sweep_rows.empty()) << table << " " << label;
      for (std::size_t r = 0; r < sweep_rows.size(); ++r)
      {
        const auto& row = sweep.rows[sweep_rows[r]];
        EXPECT_EQ(row.at("smoothing_length_ratio"), written[c].first);
        EXPECT_EQ(row.at("kernel"), written[c].second);
        for (const auto& column : hand.header)
          if (column != "method")
            EXPECT_EQ(row.at(column), hand.rows[hand_rows[r]].at(column))
                << table << " " << label << " " << column;
      }
    }
    // A configuration that sweeps nothing has no value for entries its kind lacks.
    for (const auto row : rows_where(sweep, {{"method", "fe"}}))
      EXPECT_EQ(sweep.rows[row].at("kernel"), "") << table;
  }
  const std::string parameters = read_text(work / "swept" / "parameters.prm");
  EXPECT_NE(parameters.find("Smoothing length ratio as h: 2, 3"), std::string::npos)
      << "parameters.prm records the sweep as the file gave it";
  EXPECT_NE(read_text(work / "swept" / "summary.md").find("| proj[h=3;kernel=wendland-c2] |"),
            std::string::npos);
}

/// 21 particles of the corrected projection on the bar into `directory`, h / dx swept over
/// `ratios`.
std::string swept_ratios(const std::string& directory, const std::string& ratios)
{
  return "set Output directory = " + directory +
         "\nset Methods = proj\nsubsection Method proj\n  set Kind = mfpm-corrected\n"
         "  set Number of particles = 21\n  set Sweep = Smoothing length ratio as h: " +
         ratios + "\nend\n";
}

TEST_F(SweepRun, InvalidCombinationsAreRefusedOrSkippedAndListed)
{
  const std::string file = swept_ratios("results", "2, 1e6");
  write_text(work / "refused.prm", file);
  const RunResult refused = sphfem("refused.prm");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("configuration 'proj[h=1e6]'"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("Skip invalid combinations"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(work / "results"));

  write_text(work / "skipped.prm", "set Skip invalid combinations = true\n" + file);
  const RunResult skipped = sphfem("skipped.prm");
  ASSERT_EQ(skipped.exit_code, 0) << skipped.err;
  EXPECT_NE(skipped.out.find("1 method configurations (1 skipped)"), std::string::npos)
      << skipped.out;
  EXPECT_NE(skipped.out.find("configuration 'proj[h=1e6]' is skipped"), std::string::npos)
      << skipped.out;
  const Csv spectrum = read_csv(work / "results" / "spectrum.csv");
  EXPECT_FALSE(rows_where(spectrum, {{"method", "proj[h=2]"}}).empty());
  EXPECT_TRUE(rows_where(spectrum, {{"method", "proj[h=1e6]"}}).empty());
  const std::string summary = read_text(work / "results" / "summary.md");
  EXPECT_NE(summary.find("| proj[h=1e6] | entry 'Smoothing length ratio'"), std::string::npos)
      << "the summary lists the skipped configuration with its reason";

  // A moment matrix found singular only while it is assembled (h = 1.5 dx at the ends of the
  // bar): the spectrum study skips that configuration too, or stops naming it.
  const std::string singular = swept_ratios("singular", "1.5, 2");
  write_text(work / "singular.prm", singular);
  const RunResult stopped = sphfem("singular.prm");
  EXPECT_EQ(stopped.exit_code, 2);
  EXPECT_NE(stopped.err.find("subsection 'Method proj[h=1.5]'"), std::string::npos) << stopped.err;
  EXPECT_NE(stopped.err.find("moment matrix singular"), std::string::npos) << stopped.err;
  write_text(work / "singular-skipped.prm", "set Skip invalid combinations = true\n" + singular);
  const RunResult went_on = sphfem("singular-skipped.prm");
  ASSERT_EQ(went_on.exit_code, 0) << went_on.err;
  EXPECT_NE(went_on.out.find("proj[h=1.5]: skipped: particle 0"), std::string::npos) << went_on.out;
  const Csv rest = read_csv(work / "singular" / "spectrum.csv");
  EXPECT_TRUE(rows_where(rest, {{"method", "proj[h=1.5]"}}).empty());
  EXPECT_EQ(rows_where(rest, {{"method", "proj[h=2]"}}).size(), 19u);
  EXPECT_NE(read_text(work / "singular" / "summary.md").find("| proj[h=1.5] | particle 0"),
            std::string::npos);

  write_text(work / "all-skipped.prm",
             "set Skip invalid combinations = true\n" + swept_ratios("none", "1e5, 1e6"));
  const RunResult none = sphfem("all-skipped.prm");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("every configuration of the sweeps is invalid"), std::string::npos)
      << none.err;
}

TEST_F(SweepRun, ConfigurationsSideBySideGiveTheSerialSpectra)
{
  if (std::thread::hardware_concurrency() < 2)
    GTEST_SKIP() << "one core: the configurations run one after another anyway";
  const auto on_one_thread = [&](const std::string& file) {
    ::setenv("DEAL_II_NUM_THREADS", "1", 1);
    const RunResult result = sphfem(file);
    ::unsetenv("DEAL_II_NUM_THREADS");
    return result;
  };
  // `file`, which writes `directory`, on one thread, its output kept in `directory`-serial,
  // then on the cores, where the log must say that `study` computed its configurations two at
  // a time: the second run.
  const auto serial_then_shared = [&](const std::string& file, const std::string& directory,
                                      const std::string& study) {
    const RunResult serial = on_one_thread(file);
    EXPECT_EQ(serial.exit_code, 0) << serial.err;
    fs::remove_all(work / (directory + "-serial"));
    fs::copy(work / directory, work / (directory + "-serial"), fs::copy_options::recursive);
    const RunResult shared = sphfem(file);
    EXPECT_EQ(shared.exit_code, 0) << shared.err;
    EXPECT_NE(shared.out.find(study + ": 2 configurations at a time, one per thread"),
              std::string::npos)
        << shared.out;
    return shared;
  };
  // `csv` of the serial run of `file` and of the shared one.
  const auto serial_and_shared_csv = [&](const std::string& file, const std::string& directory,
                                         const std::string& study, const std::string& csv) {
    serial_then_shared(file, directory, study);
    return std::make_pair(read_csv(work / (directory + "-serial") / csv),
                          read_csv(work / directory / csv));
  };
  write_text(work / "sweep.prm",
             "set Dimension = 2\nset Output directory = results\nset Overwrite = true\n"
             "set Methods = p, fe\n"
             "subsection Domain\n  set Boundary = fixed\nend\n"
             "subsection Method p\n  set Kind = mfpm-corrected\n"
             "  set Number of particles = 11\n"
             "  set Sweep = Smoothing length ratio as h: 1.6, 2, 2.5; Kernel: cubic-spline, "
             "wendland-c2\nend\n"
             "subsection Method fe\n  set Kind = fem\n  set Number of elements = 10\nend\n");
  const RunResult serial = on_one_thread("sweep.prm");
  ASSERT_EQ(serial.exit_code, 0) << serial.err;
  EXPECT_EQ(serial.out.find("at a time"), std::string::npos) << serial.out;
  const Csv one = read_csv(work / "results" / "spectrum.csv");

  const RunResult shared = sphfem("sweep.prm");
  ASSERT_EQ(shared.exit_code, 0) << shared.err;
  EXPECT_NE(shared.out.find("spectrum: 2 configurations at a time, one per thread"),
            std::string::npos)
      << shared.out;
  // The progress lines come in the order of the configurations, as in the serial run.
  const auto position = [&](const std::string& label) {
    return shared.out.find("] " + label + " (");
  };
  EXPECT_LT(position("p[h=1.6;kernel=cubic-spline]"), position("p[h=1.6;kernel=wendland-c2]"));
  EXPECT_LT(position("p[h=2.5;kernel=wendland-c2]"), position("fe"));
  const Csv two = read_csv(work / "results" / "spectrum.csv");

  ASSERT_EQ(one.rows.size(), two.rows.size());
  for (std::size_t r = 0; r < one.rows.size(); ++r)
  {
    EXPECT_EQ(one.rows[r].at("method"), two.rows[r].at("method"));
    EXPECT_EQ(one.rows[r].at("n"), two.rows[r].at("n"));
    const double a = one.number(r, "lambda_re"), b = two.number(r, "lambda_re");
    EXPECT_NEAR(a, b, 1e-12 * std::abs(a)) << one.rows[r].at("method") << " mode " << r;
  }

  // The frequency-convergence study shares the cores the same way, judged by its finest
  // resolution, and gives the serial rows.
  write_text(work / "convergence.prm",
             "set Dimension = 2\nset Output directory = converged\nset Overwrite = true\n"
             "set Study = frequency-convergence, operator-consistency, convergence, static, "
             "dispersion\n"
             "set Methods = p, fe\n"
             "subsection Domain\n  set Boundary = fixed\nend\n"
             "subsection Study frequency-convergence\n  set Resolutions = 8, 16\nend\n"
             "subsection Study operator-consistency\n  set Resolutions = 8, 16\nend\n"
             "subsection Study convergence\n  set Resolutions = 8, 16\nend\n"
             "subsection Method p\n  set Kind = mfpm\n"
             "  set Sweep = Smoothing length ratio as h: 1.6, 2; Kernel: cubic-spline, "
             "wendland-c2\nend\n"
             "subsection Method fe\n  set Kind = fem\nend\n");
  const RunResult serial_convergence = on_one_thread("convergence.prm");
  ASSERT_EQ(serial_convergence.exit_code, 0) << serial_convergence.err;
  EXPECT_NE(serial_convergence.out.find("frequency-convergence: one after another, on one thread"),
            std::string::npos)
      << serial_convergence.out;
  const Csv rows_one = read_csv(work / "converged" / "frequency-convergence.csv");
  const Csv consistency_one = read_csv(work / "converged" / "consistency.csv");
  const Csv static_one = read_csv(work / "converged" / "convergence.csv");
  const Csv solutions_one = read_csv(work / "converged" / "static.csv");
  const std::string symbols_one = read_text(work / "converged" / "dispersion.csv");
  const RunResult shared_convergence = sphfem("convergence.prm");
  ASSERT_EQ(shared_convergence.exit_code, 0) << shared_convergence.err;
  for (const std::string study :
       {"frequency-convergence", "operator-consistency", "convergence", "static", "dispersion"})
    EXPECT_NE(shared_convergence.out.find(study + ": 2 configurations at a time, one per thread"),
              std::string::npos)
        << shared_convergence.out;
  EXPECT_LT(shared_convergence.out.find("] p[h=1.6;kernel=cubic-spline], "),
            shared_convergence.out.find("] fe, "))
      << shared_convergence.out;
  const Csv rows_two = read_csv(work / "converged" / "frequency-convergence.csv");
  ASSERT_EQ(rows_one.rows.size(), rows_two.rows.size());
  ASSERT_GT(rows_one.rows.size(), 0u);
  for (std::size_t r = 0; r < rows_one.rows.size(); ++r)
  {
    EXPECT_EQ(rows_one.rows[r].at("method"), rows_two.rows[r].at("method"));
    EXPECT_EQ(rows_one.rows[r].at("mode"), rows_two.rows[r].at("mode"));
    const double a = rows_one.number(r, "omega_ratio"), b = rows_two.number(r, "omega_ratio");
    if (std::isnan(a) && std::isnan(b))
      continue;
    EXPECT_NEAR(a, b, 1e-12 * std::abs(a)) << rows_one.rows[r].at("method") << " row " << r;
  }
  // The derivatives' and the static solutions' errors: deal.II's own threads (off in the
  // serial run) sum a norm in another order, the sparse factorisation's BLAS has another
  // number of threads, no more (the solutions are of order one: round-off of 1e-13 at most).
  const auto same_errors = [](const Csv& one, const Csv& two, const std::string& column) {
    ASSERT_EQ(one.rows.size(), two.rows.size()) << column;
    for (std::size_t r = 0; r < one.rows.size(); ++r)
    {
      EXPECT_EQ(one.rows[r].at("method"), two.rows[r].at("method")) << column;
      const double a = one.number(r, column), b = two.number(r, column);
      if (!(std::isnan(a) && std::isnan(b)))
        EXPECT_NEAR(a, b, 1e-10 * std::abs(a) + 1e-13) << column << " row " << r;
    }
  };
  same_errors(consistency_one, read_csv(work / "converged" / "consistency.csv"), "error_d2_max");
  same_errors(static_one, read_csv(work / "converged" / "convergence.csv"), "error_max");
  same_errors(solutions_one, read_csv(work / "converged" / "static.csv"), "error_max");
  // A symbol is a sum over a lattice row: the same arithmetic in any thread.
  EXPECT_EQ(read_text(work / "converged" / "dispersion.csv"), symbols_one);

  // The stability map too: the same counts, lambda_1 to round-off.
  write_text(work / "map.prm",
             "set Dimension = 2\nset Output directory = map\nset Overwrite = true\n"
             "set Study = stability-map\nset Methods = p\n"
             "subsection Domain\n  set Boundary = fixed\nend\n"
             "subsection Method p\n  set Kind = mfpm\n  set Number of particles = 9\n"
             "  set Sweep = Smoothing length ratio as h: 1.6, 2; Kernel: cubic-spline, "
             "wendland-c2\nend\n");
  const auto [map_one, map_two] =
      serial_and_shared_csv("map.prm", "map", "stability-map", "stability-map.csv");
  ASSERT_EQ(map_one.rows.size(), 4u);
  ASSERT_EQ(map_two.rows.size(), 4u);
  for (std::size_t r = 0; r < 4; ++r)
    for (const auto& column : map_one.header)
      if (column == "lambda_1_error" || column == "lowest_over_exact")
        EXPECT_NEAR(map_one.number(r, column), map_two.number(r, column),
                    1e-10 * std::abs(map_one.number(r, column)))
            << column << " row " << r;
      else
        EXPECT_EQ(map_one.rows[r].at(column), map_two.rows[r].at(column)) << column << " row " << r;

  // The transient study: a configuration with all its schemes one task, the runs numbered and
  // reported in the order of the configurations, the serial run's errors and periods.
  write_text(work / "transient.prm",
             "set Output directory = transient\nset Overwrite = true\n"
             "set Study = transient\nset Methods = p, fe\n"
             "subsection Bar\n  set Right end = free\nend\n"
             "subsection Study transient\n"
             "  set Time integration = central-difference, average-acceleration\n"
             "  set End time = 2\nend\n"
             "subsection Method p\n  set Kind = mfpm\n  set Number of particles = 41\n"
             "  set Sweep = Smoothing length ratio as h: 1.6, 2\nend\n"
             "subsection Method fe\n  set Kind = fem\n  set Number of elements = 40\nend\n");
  const RunResult shared_transient = serial_then_shared("transient.prm", "transient", "transient");
  const Csv runs_one = read_csv(work / "transient-serial" / "transient-summary.csv");
  const Csv history_one = read_csv(work / "transient-serial" / "transient.csv");
  const std::size_t last_particle_run =
                        shared_transient.out.find("] p[h=2], average-acceleration: "),
                    first_element_run = shared_transient.out.find("] fe, central-difference: ");
  ASSERT_NE(first_element_run, std::string::npos) << shared_transient.out;
  EXPECT_LT(last_particle_run, first_element_run) << shared_transient.out;
  const Csv runs_two = read_csv(work / "transient" / "transient-summary.csv");
  ASSERT_EQ(runs_one.rows.size(), 6u);
  ASSERT_EQ(runs_two.rows.size(), 6u);
  for (const std::string column : {"run", "method", "scheme", "N", "steps", "stable"})
    for (std::size_t r = 0; r < 6; ++r)
      EXPECT_EQ(runs_one.rows[r].at(column), runs_two.rows[r].at(column)) << column << " row " << r;
  for (const std::string column : {"dt_crit", "u_error_max", "stress_error_l2", "front_width"})
    same_errors(runs_one, runs_two, column);
  const Csv history_two = read_csv(work / "transient" / "transient.csv");
  ASSERT_EQ(history_one.rows.size(), history_two.rows.size());
  same_errors(history_one, history_two, "u");
  // The x-t field keeps its blocks, a sweep's column after `method`, and t, x and the stress
  // where the plot reads them.
  const std::string field = read_text(work / "transient" / "transient-field.csv");
  EXPECT_EQ(field.rfind("t,x,stress,run,method,smoothing_length_ratio,scheme\n", 0), 0u)
      << field.substr(0, 80);
  std::size_t blocks = 0;
  for (std::size_t at = field.find("\n\n\n"); at != std::string::npos;
       at = field.find("\n\n\n", at + 3))
    ++blocks;
  EXPECT_EQ(blocks, 6u);
  EXPECT_NE(field.find(",1,p[h=1.6],1.6,central-difference\n"), std::string::npos);
  EXPECT_NE(read_text(work / "transient" / "transient-xt.gp").find("using 2:1:"),
            std::string::npos);

  // Initial values with each configuration's own lowest mode beside them: the shift-invert runs
  // of two configurations side by side give the serial run's periods.
  write_text(work / "lowest.prm",
             "set Output directory = lowest\nset Overwrite = true\n"
             "set Study = transient\nset Methods = p\n"
             "subsection Study transient\n"
             "  set Load = initial-value\n  set Initial displacement = sin(pi * x)\n"
             "  set Compare with the lowest mode = true\n  set End time = 4\nend\n"
             "subsection Method p\n  set Kind = mfpm\n  set Number of particles = 41\n"
             "  set Sweep = Smoothing length ratio as h: 1.6, 2\nend\n");
  const auto [lowest_one, lowest_two] =
      serial_and_shared_csv("lowest.prm", "lowest", "transient", "transient-summary.csv");
  ASSERT_EQ(lowest_one.rows.size(), 2u);
  for (std::size_t r = 0; r < 2; ++r)
    EXPECT_NEAR(lowest_one.number(r, "period_lowest_mode"), 2.0, 0.01) << "row " << r;
  same_errors(lowest_one, lowest_two, "period_lowest_mode");
  same_errors(lowest_one, lowest_two, "period_measured");

  // Without a sweep the configurations keep to one after another, each with the BLAS's own
  // threads, so that their last digits are those of a run of earlier versions; unless asked.
  const std::string by_hand = "set Output directory = by-hand\nset Overwrite = true\n"
                              "set Methods = a, b\n"
                              "subsection Method a\n  set Kind = fem\nend\n"
                              "subsection Method b\n  set Kind = mfpm\nend\n";
  write_text(work / "by-hand.prm", by_hand);
  const RunResult kept = sphfem("by-hand.prm");
  ASSERT_EQ(kept.exit_code, 0) << kept.err;
  EXPECT_NE(kept.out.find("spectrum: one after another ('Parallel configurations = auto' and no "
                          "configuration is swept)"),
            std::string::npos)
      << kept.out;
  write_text(work / "asked.prm", "set Parallel configurations = true\n" + by_hand);
  const RunResult asked = sphfem("asked.prm");
  ASSERT_EQ(asked.exit_code, 0) << asked.err;
  EXPECT_NE(asked.out.find("spectrum: 2 configurations at a time"), std::string::npos) << asked.out;
}

/// A 2D run of FE_Q(1) and MFPM on the unit square, with `domain` and `study` lines in the
/// Domain and Study spectrum subsections.
std::string
square_run(const std::string& directory, const std::string& domain, const std::string& study)
{
  return "set Dimension = 2\nset Output directory = " + directory +
         "\nset Methods = fe, p\n"
         "subsection Domain\n" +
         domain +
         "end\n"
         "subsection Study spectrum\n" +
         study +
         "end\n"
         "subsection Method fe\n  set Kind = fem\n  set Number of elements = 8\nend\n"
         "subsection Method p\n  set Kind = mfpm\n  set Number of particles = 9\nend\n";
}

TEST_F(SweepRun, DomainAndStudyEntriesSweepWholeRuns)
{
  write_text(work / "runs.prm",
             square_run("runs", "  set Sweep = Boundary: fixed, free\n",
                        "  set Sweep = Highest eigenvalue as top: iteration, bound\n"));
  const RunResult swept = sphfem("runs.prm");
  ASSERT_EQ(swept.exit_code, 0) << swept.err;
  EXPECT_NE(swept.out.find("a sweep of 4 runs"), std::string::npos) << swept.out;
  const std::vector<std::string> labels = {
      "boundary=fixed,top=iteration", "boundary=fixed,top=bound", "boundary=free,top=iteration",
      "boundary=free,top=bound"};
  // The first entry varies slowest; each run in its directory, the joined table beside them.
  EXPECT_LT(swept.out.find("run 1/4: " + labels[0]), swept.out.find("run 4/4: " + labels[3]));
  const Csv joined = read_csv(work / "runs" / "spectrum.csv");
  ASSERT_GE(joined.header.size(), 3u);
  EXPECT_EQ(joined.header[1], "boundary");
  EXPECT_EQ(joined.header[2], "highest_eigenvalue");
  std::size_t rows = 0;
  for (const auto& label : labels)
  {
    const Csv own = read_csv(work / "runs" / label / "spectrum.csv");
    rows += own.rows.size();
    ASSERT_FALSE(own.rows.empty()) << label;
    EXPECT_EQ(own.header, joined.header) << label;
  }
  EXPECT_EQ(joined.rows.size(), rows);
  // Only what the runs wrote is joined: not a CSV file left in their directories.
  for (const auto& label : labels)
    write_text(work / "runs" / label / "stale.csv", "method,x\nold,1\n");
  ASSERT_EQ(sphfem("-q runs.prm").exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(work / "runs" / "stale.csv"));
  EXPECT_EQ(read_csv(work / "runs" / "spectrum.csv").rows.size(), rows);
  EXPECT_NE(
      read_text(work / "runs" / "summary.md").find("| boundary=free,top=bound | free | bound |"),
      std::string::npos);

  // A run of the sweep is the run of a file that sets its values by hand.
  write_text(work / "by-hand.prm", square_run("by-hand", "  set Boundary = free\n",
                                              "  set Highest eigenvalue = bound\n"));
  ASSERT_EQ(sphfem("-q by-hand.prm").exit_code, 0);
  for (const std::string table : {"spectrum.csv", "spectrum-summary.csv"})
  {
    const Csv hand = read_csv(work / "by-hand" / table);
    const Csv run = read_csv(work / "runs" / labels[3] / table);
    ASSERT_EQ(run.rows.size(), hand.rows.size()) << table;
    for (std::size_t r = 0; r < hand.rows.size(); ++r)
    {
      EXPECT_EQ(run.rows[r].at("boundary"), "free") << table;
      for (const auto& column : hand.header)
        EXPECT_EQ(run.rows[r].at(column), hand.rows[r].at(column)) << table << " " << column;
    }
  }
  // Its parameters.prm is that file: the values set, no sweep left, its own directory.
  const std::string parameters = read_text(work / "runs" / labels[3] / "parameters.prm");
  EXPECT_EQ(parameters.find("fixed, free"), std::string::npos) << parameters;
  EXPECT_NE(parameters.find("runs/" + labels[3]), std::string::npos) << parameters;
  EXPECT_NE(read_text(work / "runs" / "parameters.prm").find("Boundary: fixed, free"),
            std::string::npos);
}

TEST_F(SweepRun, SweepsOfWholeRunsRefuseBadInputBeforeAnythingRuns)
{
  const auto refused = [&](const std::string& domain, const std::string& study,
                           const std::string& message, const std::string& extra = "") {
    write_text(work / "bad.prm", extra + square_run("bad", domain, study));
    const RunResult result = sphfem("bad.prm");
    EXPECT_EQ(result.exit_code, 2) << domain << study;
    EXPECT_NE(result.err.find(message), std::string::npos) << result.err;
    EXPECT_FALSE(std::filesystem::exists(work / "bad")) << "nothing is written";
  };
  refused("  set Sweep = Colour: red, blue\n", "",
          "subsection 'Domain': entry 'Sweep': 'Colour' is not an entry of this subsection");
  refused("  set Sweep = Boundary:\n", "",
          "subsection 'Domain': entry 'Sweep', 'Boundary': the list of values is empty");
  // Each run is read as a file of its own would be: its values are checked there.
  refused("  set Sweep = Boundary: fixed, sticky\n", "", "run 'boundary=sticky': ");
  refused("  set Sweep = Boundary: fixed, sticky\n", "", "'sticky' is not allowed");
  refused("", "  set Sweep = Number of modes: 5, many\n",
          "run 'number-of-modes=many': subsection 'Study spectrum': entry 'Sweep', 'Number of "
          "modes': value 'many' is not allowed");
  refused("  set Sweep = Boundary: fixed, fixed\n", "", "value 'fixed' is listed twice");
  refused("  set Sweep = Shape: box, a/b\n", "",
          "value 'a/b' cannot be part of the name of the run's directory");
  refused("  set Sweep = Boundary: fixed, free\n",
          "  set Sweep = Mode ordering as boundary: sorted\n",
          "its name in the labels, 'boundary', is that of an entry swept in another subsection");
  refused("  set Sweep = Boundary: fixed, free\n", "",
          "expand into 2 runs, more than entry 'Maximum configurations' = 1",
          "set Maximum configurations = 1\n");
}
} // namespace
} // namespace sphfem::testing

#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sphfem
{
namespace
{
/// What a structural dynamicist reads off one spectrum.
struct SpectrumFigures
{
  double omega_max = 0.0; ///< c sqrt(max |lambda|)
  unsigned int complex = 0;
  unsigned int negative_real = 0;
  unsigned int spurious = 0;
  double within_1_percent = 0.0;
  double within_10_percent = 0.0;

  /// Stability limit of the central-difference scheme, 2 / omega_max.
  double critical_time_step() const { return 2.0 / omega_max; }

  /// `highest` is the largest eigenvalue when the spectrum is partial (NaN otherwise).
  SpectrumFigures(const FrequencyRatioSpectrum& spectrum,
                  const double wave_speed,
                  const double highest)
  {
    double largest = 0.0;
    unsigned int accurate_1 = 0, accurate_10 = 0;
    for (const SpectrumMode& mode : spectrum.modes)
    {
      largest = std::max(largest, std::abs(mode.lambda));
      complex += mode.lambda.imag() != 0.0;
      negative_real += mode.lambda.real() < 0.0;
      spurious += mode.spurious;
      const double error = std::abs(mode.omega_ratio - 1.0);
      accurate_1 += !mode.spurious && error <= 0.01;
      accurate_10 += !mode.spurious && error <= 0.1;
    }
    omega_max = wave_speed * std::sqrt(std::isnan(highest) ? largest : highest);
    // Of the modes computed: all of them, or those a partial solve returned.
    within_1_percent = double(accurate_1) / spectrum.n_modes();
    within_10_percent = double(accurate_10) / spectrum.n_modes();
  }
};

/// The `spectrum` study: omega_h / omega_n of every mode of every method on the same bar,
/// written to spectrum.csv (the contract other tools read), with the figures of each
/// spectrum in spectrum-summary.csv and a plot.
class SpectrumStudy : public Study
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(
        prm, "Mode ordering", "sorted", dealii::Patterns::Selection("sorted|matched"),
        "sorted: mode n is the n-th eigenvalue in increasing Re(lambda) (the seed's reading); "
        "matched: each computed mode is identified with an exact mode by the modal assurance "
        "criterion (MAC) of its eigenvector against the exact shapes, so that spurious modes "
        "are named as such instead of shifting every later mode. spectrum.csv then has two "
        "more columns, mac and spurious.");
    declare_entry(
        prm, "Minimum MAC", "0.5", dealii::Patterns::Double(0.0, 1.0),
        "matched ordering: a mode whose largest MAC against every exact shape is below this is "
        "spurious.");
    declare_entry(
        prm, "Spurious frequency ratio", "0.1", dealii::Patterns::Double(0.0, 1.0),
        "matched ordering: a mode below this fraction of its exact frequency (less than its "
        "square of the exact strain energy), or with Re(lambda) < 0, is a spurious "
        "zero-energy mode.");
    declare_entry(
        prm, "Eigen solver", "auto", dealii::Patterns::Selection("dense|arpack|auto"),
        "dense: every eigenvalue by LAPACK (O(N^3), up to a few thousand unknowns); arpack: "
        "'Number of modes' of them by ARPACK in shift-invert mode with a sparse direct "
        "factorisation, and the highest one for dt_crit; auto: dense up to " +
            std::to_string(largest_dense_problem) + " unknowns, arpack above.");
    declare_entry(prm, "Number of modes", "20", dealii::Patterns::Integer(1),
                  "arpack: how many modes to compute (the lowest ones, or those nearest 'Target "
                  "frequency'); modes not computed are absent from spectrum.csv.");
    declare_entry(
        prm, "Target frequency", "0", dealii::Patterns::Double(0.0),
        "arpack: 0 for the lowest modes, or the angular frequency omega (rad/s) whose nearest "
        "modes are wanted; then the mode numbers come from the matched ordering.");
  }

  /// The largest problem `auto` solves densely.
  static constexpr unsigned int largest_dense_problem = 2500;

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    matched = prm.get("Mode ordering") == "matched";
    matching.minimum_mac = prm.get_double("Minimum MAC");
    matching.spurious_frequency_ratio = prm.get_double("Spurious frequency ratio");
    solver = prm.get("Eigen solver");
    n_wanted = prm.get_integer("Number of modes");
    target_frequency = prm.get_double("Target frequency");
    if (target_frequency > 0.0 && !matched)
      throw InputError(
          "entry 'Target frequency' = " + prm.get("Target frequency") +
          " needs 'Mode ordering = matched': the number of a mode found near a target is "
          "known only from its shape");
  }

  StudyOutput run(const RunDescription& run, RunLog& log) const override
  {
    std::vector<std::string> columns = {"method",      "n",         "N",        "n_over_N",
                                        "omega_ratio", "lambda_re", "lambda_im"};
    if (matched)
      columns.insert(columns.end(), {"mac", "spurious"});
    CsvTable table(columns);
    CsvTable figures_table({"method", "N", "computed", "omega_max", "dt_crit", "complex",
                            "negative_real", "spurious", "within_1pct", "within_10pct"});
    std::ostringstream summary;
    summary
        << "## Spectrum (" << (matched ? "matched" : "sorted") << " ordering)\n\n"
        << "omega_max = c sqrt(max |lambda|) and dt_crit = 2 / omega_max, the stability limit of "
           "the "
           "central-difference scheme; the last two columns are the fractions of the computed "
           "modes "
           "within 1% and 10% of exact"
        << (matched ? ", spurious ones not counted"
                    : "; spurious modes are identified in the matched ordering only")
        << ". Data: [spectrum.csv](spectrum.csv), [spectrum-summary.csv](spectrum-summary.csv).\n\n"
        << "| method | modes | omega_max | dt_crit | complex | Re(lambda) < 0 | spurious | within "
           "1% | within 10% |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";

    GnuplotScript plot("spectrum", "Numerical spectra: omega_h / omega against n / N");
    plot.set("set xlabel \"n / N\"").set("set ylabel \"omega_h / omega\"").set("set xrange [0:1]");
    plot.function("1", "with lines dashtype 2 linecolor rgb \"black\"", "exact");

    log.begin("spectrum", run.methods.size());
    for (const auto& configuration : run.methods)
    {
      const std::string stage = "spectrum/" + configuration.label;
      const Solved solved = for_configuration(run, configuration, [&] {
        const DiscreteProblem problem = [&] {
          const auto timing = log.stage(stage + "/assemble");
          return configuration.method->eigenproblem(run.bar, configuration.method->resolution());
        }();
        const auto timing = log.stage(stage + "/eigenvalues");
        return solve(run, problem);
      });
      const FrequencyRatioSpectrum& spectrum = solved.spectrum;

      const unsigned int N = spectrum.total_modes;
      for (const SpectrumMode& mode : spectrum.modes)
      {
        table.new_row()
            .add(configuration.label)
            .add(mode.n)
            .add(N)
            .add(double(mode.n) / N)
            .add(mode.omega_ratio)
            .add(mode.lambda.real())
            .add(mode.lambda.imag());
        if (matched)
          table.add(mode.mac).add(static_cast<unsigned int>(mode.spurious));
      }

      const SpectrumFigures figures(spectrum, run.bar.wave_speed(), solved.highest);
      figures_table.new_row()
          .add(configuration.label)
          .add(N)
          .add(spectrum.n_modes())
          .add(figures.omega_max)
          .add(figures.critical_time_step())
          .add(figures.complex)
          .add(figures.negative_real);
      if (matched)
        figures_table.add(figures.spurious);
      else
        figures_table.add(std::string());
      figures_table.add(figures.within_1_percent).add(figures.within_10_percent);

      summary << std::setprecision(4) << "| " << configuration.label << " | "
              << (spectrum.n_modes() < N ? std::to_string(spectrum.n_modes()) + " of "
                                         : std::string())
              << N << " | " << figures.omega_max << " | " << figures.critical_time_step() << " | "
              << figures.complex << " | " << figures.negative_real << " | "
              << (matched ? std::to_string(figures.spurious) : std::string("-")) << " | "
              << std::setprecision(3) << 100 * figures.within_1_percent << "% | "
              << 100 * figures.within_10_percent << "% |\n";

      plot.curve(
          "spectrum.csv",
          GnuplotScript::rows_of(configuration.label, "4", matched ? "($9 == 0 ? $5 : 1/0)" : "$5"),
          "with lines linewidth 2", configuration.label);

      std::ostringstream line;
      line << configuration.label << " (" << configuration.method->description() << "): ";
      if (spectrum.n_modes() < N)
        line << spectrum.n_modes() << " of ";
      line << N << " modes, dt_crit " << std::setprecision(4) << figures.critical_time_step()
           << ", " << figures.complex / 2 << " complex pairs, " << figures.negative_real
           << " with Re(lambda) < 0";
      if (matched)
        line << ", " << figures.spurious << " spurious";
      if (spectrum.has_rigid_mode)
        line << "; rigid-body mode lambda = " << spectrum.rigid_mode_lambda.real() << " skipped";
      log.step_done(line.str());
    }

    StudyOutput output;
    output.files = {{"spectrum.csv", table.str()},
                    {"spectrum-summary.csv", figures_table.str()},
                    {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

private:
  /// The modes of one configuration and, for a partial spectrum, its highest eigenvalue.
  struct Solved
  {
    FrequencyRatioSpectrum spectrum;
    double highest = std::numeric_limits<double>::quiet_NaN();
  };

  Solved solve(const RunDescription& run, const DiscreteProblem& problem) const
  {
    const bool partial =
        solver == "arpack" || (solver == "auto" && problem.size() > largest_dense_problem);
    Solved solved;
    if (!partial)
    {
      solved.spectrum =
          matched ? matched_frequency_ratio_spectrum(run.bar, problem.coordinates,
                                                     compute_eigenpairs(problem, true), matching)
                  : frequency_ratio_spectrum(run.bar, compute_all_eigenvalues(problem));
      return solved;
    }
    // Below every eigenvalue of a stable method for the lowest modes (a free-free bar's rigid
    // mode is then among them), at (omega / c)^2 for a target.
    const double c = run.bar.wave_speed();
    const double shift = target_frequency > 0.0 ? std::pow(target_frequency / c, 2)
                                                : -0.5 * std::pow(run.bar.exact_wavenumber(1), 2);
    const unsigned int total = problem.size() - (run.bar.has_rigid_mode() ? 1 : 0);
    const unsigned int wanted =
        std::min(n_wanted + (run.bar.has_rigid_mode() ? 1 : 0), problem.size() - 3);
    const Eigenpairs pairs = arpack_eigenpairs(problem, wanted, shift);
    solved.spectrum = matched ? matched_frequency_ratio_spectrum(run.bar, problem.coordinates,
                                                                 pairs, matching, total)
                              : frequency_ratio_spectrum(run.bar, pairs.values, total);
    solved.highest = arpack_highest_eigenvalue(problem).real();
    return solved;
  }

  bool matched = false;
  ModeMatching matching;
  std::string solver = "auto";
  unsigned int n_wanted = 20;
  double target_frequency = 0.0;
};
} // namespace

SPHFEM_REGISTER_STUDY(SpectrumStudy,
                      "spectrum",
                      "omega_h/omega for every mode of every method, in spectrum.csv, with "
                      "dt_crit and the accurate fractions in spectrum-summary.csv")
} // namespace sphfem

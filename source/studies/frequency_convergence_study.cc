#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/convergence_tools.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>
#include <sphfem/studies/parallel_tasks.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

namespace sphfem
{
namespace
{
/// |omega_h / omega - 1|, or "not found" when no non-spurious mode of that number was
/// identified (a spectrum whose lowest modes are all spurious or complex).
std::string error_text(const double ratio)
{
  if (std::isnan(ratio))
    return "not found";
  std::ostringstream text;
  text << std::setprecision(3) << std::abs(ratio - 1.0);
  return text.str();
}

/// An observed rate, or "-" where there is none (the coarsest resolution, a mode not found).
std::string rate_text(const double rate)
{
  if (std::isnan(rate))
    return "-";
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << rate;
  return text.str();
}

/// One configuration swept over the resolutions.
struct FrequencyRecord
{
  std::string label;
  unsigned int polynomial_degree;
  std::vector<double> h;
  std::vector<unsigned int> n_unknowns;
  /// ratios[mode][resolution]: omega_h / omega of exact mode `mode + 1`.
  std::vector<std::vector<double>> ratios;
  /// How many of the lowest modes are within 1%, at each resolution.
  std::vector<unsigned int> within;
  /// Whether every mode identified was within 1% (only the lowest ones being identified):
  /// `within` is then a lower bound.
  std::vector<bool> at_least;
};

/// The `frequency-convergence` study: omega_h / omega of the first modes (identified by their
/// shapes, or in increasing order where no exact shapes are known) for a list of resolutions,
/// with rates, and how many unknowns per wavelength a method needs for 1% frequency error.
template <int dim>
class FrequencyConvergenceStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_resolutions(prm, dim == 1 ? "10, 20, 40, 80, 160, 320" : "4, 8, 16", dim);
    declare_entry(prm, "Modes", "4", dealii::Patterns::Integer(1),
                  "How many of the lowest exact modes to follow (counted with multiplicity).");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    resolutions = parse_resolutions(prm);
    n_modes = prm.get_integer("Modes");
  }

  bool takes_prestress() const override { return true; }

  void check(const RunDescription<dim>& run) const override
  {
    for (const unsigned int n : resolutions)
      run.check_resolution(n, "Resolutions");
    const unsigned int known = run.domain.exact_spectrum().n_known_modes();
    if (n_modes > known)
      throw InputError("entry 'Modes' = " + std::to_string(n_modes) + ": only " +
                       std::to_string(known) + " exact eigenvalues are known for this domain (" +
                       run.domain.description() + ")");
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    const ExactSpectrum<dim>& exact = run.domain.exact_spectrum();
    const ParallelPlan plan =
        announced_plan(run, log, "frequency-convergence", run.methods.size() * resolutions.size(),
                       *std::max_element(resolutions.begin(), resolutions.end()));
    const std::vector<FrequencyRecord> records = records_of_configurations<FrequencyRecord>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          // The exact spectrum extends its caches as it is queried: a copy per thread.
          std::optional<ExactSpectrum<dim>> own;
          if (plan.threads > 1)
            own.emplace(exact);
          return converged_record(run, run.methods[c], own ? *own : exact, log, lines);
        });
    return render(run, records);
  }

private:
  /// One configuration at every resolution, with a progress line for each.
  FrequencyRecord converged_record(const RunDescription<dim>& run,
                                   const MethodConfiguration<dim>& configuration,
                                   const ExactSpectrum<dim>& exact,
                                   RunLog& log,
                                   std::vector<std::string>& lines) const
  {
    FrequencyRecord record{configuration.label,
                           configuration.method->polynomial_degree(),
                           {},
                           {},
                           std::vector<std::vector<double>>(n_modes),
                           {},
                           {}};
    for (const unsigned int n : resolutions)
    {
      const FrequencyRatioSpectrum spectrum = for_configuration(run, configuration, [&] {
        const auto timing = log.stage("frequency-convergence/" + configuration.label);
        const DiscreteProblem<dim> problem = configuration.method->eigenproblem(run.domain, n);
        return spectrum_of(exact, run.domain, problem);
      });
      record.h.push_back(run.domain.spacing(n));
      record.n_unknowns.push_back(spectrum.total_modes);
      // Physical modes come first, by exact mode number.
      unsigned int within = 0;
      for (const auto& mode : spectrum.modes)
        if (!mode.spurious && mode.n == within + 1 && std::abs(mode.omega_ratio - 1.0) <= 0.01)
          ++within;
      record.within.push_back(within);
      // Every mode compared was within 1%: the lowest ones of a partial spectrum, or all the
      // reference values of a domain without a closed form (the L-shape's five).
      record.at_least.push_back(
          (spectrum.n_modes() < spectrum.total_modes && within == spectrum.n_modes()) ||
          within >= exact.n_known_modes());
      for (unsigned int m = 1; m <= n_modes; ++m)
      {
        double ratio = std::numeric_limits<double>::quiet_NaN();
        for (const auto& mode : spectrum.modes)
          if (!mode.spurious && mode.n == m)
            ratio = mode.omega_ratio;
        record.ratios[m - 1].push_back(ratio);
      }
      std::ostringstream line;
      line << configuration.label << ", " << record.n_unknowns.back() << " modes: " << within
           << " lowest within 1%, mode 1 error " << error_text(record.ratios[0].back());
      lines.push_back(line.str());
    }
    return record;
  }

  /// The lowest modes of `problem` against the exact ones: every mode of a bar by the dense
  /// solver, matched by shape as the bar's numbers have always been; in 2D and 3D every mode
  /// up to 400 unknowns (dense), the lowest max(3 Modes + 30, 100) above (ARPACK), matched by
  /// shape where exact shapes are known, in increasing order otherwise.
  FrequencyRatioSpectrum spectrum_of(const ExactSpectrum<dim>& exact,
                                     const Domain<dim>& domain,
                                     const DiscreteProblem<dim>& problem) const
  {
    const unsigned int n_rigid = exact.n_rigid_modes();
    const unsigned int total = problem.size() - n_rigid;
    if (dim == 1)
    {
      Eigenpairs pairs = compute_eigenpairs(problem, true);
      return matched_frequency_ratio_spectrum(exact, problem.coordinates, problem.components, pairs,
                                              ModeMatching());
    }
    Eigenpairs pairs;
    if (problem.size() > largest_dense_problem)
    {
      const double k1 = std::isnan(exact.wavenumber(1))
                            ? dealii::numbers::PI / domain.characteristic_length()
                            : exact.wavenumber(1);
      pairs = arpack_eigenpairs(
          problem, std::min(std::max(3 * n_modes + 30, partial_modes), problem.size() - 3),
          -0.5 * k1 * k1);
    }
    else
    {
      pairs = compute_eigenpairs(problem, exact.has_shapes());
      const unsigned int window = std::max(2 * n_modes, identified_modes) + n_rigid;
      if (pairs.values.size() > window)
      {
        pairs.values.resize(window);
        if (!pairs.vectors.empty())
          pairs.vectors.resize(window);
      }
    }
    if (!exact.has_shapes())
      return frequency_ratio_spectrum(exact, pairs.values, total);
    return matched_frequency_ratio_spectrum(exact, problem.coordinates, problem.components, pairs,
                                            ModeMatching(),
                                            pairs.values.size() < problem.size() ? total : 0);
  }

  StudyOutput render(const RunDescription<dim>& run,
                     const std::vector<FrequencyRecord>& records) const
  {
    const ExactSpectrum<dim>& exact = run.domain.exact_spectrum();
    CsvTable table({"method", "N", "h", "mode", "omega_ratio", "error", "rate"});
    CsvTable accuracy({"method", "N", "h", "modes_within_1pct", "unknowns_per_wavelength_1pct"});
    std::ostringstream summary;
    summary
        << "## Convergence of the frequencies\n\n"
        << (exact.has_shapes() ? "Modes identified by their shapes (matched ordering)"
                               : "Modes in increasing order (sorted ordering: no exact shapes "
                                 "are known for this domain)")
        << "; error = |omega_h / omega - 1|. "
           "Unknowns per wavelength for 1%: the wavelength 2 pi / k_n of the highest mode n up to "
           "which every mode is within 1% of exact (for elasticity k = omega / c_S, the shear "
           "wave's), over the mean spacing (V / N)^(1/d) of the N points (the unknowns over the "
           "field's components), at the finest resolution: what a method needs to resolve a wave "
           "to 1% (<= "
           "where every mode compared was within 1%: in 2D and 3D above 400 unknowns only the "
           "lowest max(3 Modes + 30, 100) are). "
           "Data: [frequency-convergence.csv](frequency-convergence.csv), "
           "[frequency-accuracy.csv](frequency-accuracy.csv).\n\n"
        << "| method | finest N | error of mode 1 | rate of mode 1 | error of mode " << n_modes
        << " | rate of mode " << n_modes
        << " | unknowns per wavelength for 1% |\n|---|---|---|---|---|---|---|\n";
    GnuplotScript plot = log_log_error_plot("frequency-convergence",
                                            "Frequency error of modes 1 and " +
                                                std::to_string(n_modes) + " against h",
                                            "|omega_h / omega - 1|");
    ReferenceSlopes slopes;

    for (const FrequencyRecord& record : records)
    {
      const auto& h = record.h;
      double unknowns_per_wavelength = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t k = 0; k < h.size(); ++k)
      {
        // Unknowns per wavelength: the wavelength 2 pi / k over the mean spacing (V / N)^(1/d).
        const unsigned int within = record.within[k];
        // The points carry n_components unknowns each; 2 pi / k is the shortest wavelength at
        // the frequency (elasticity: the shear wave's).
        const double n_points = double(record.n_unknowns[k]) / run.domain.n_components();
        unknowns_per_wavelength = within > 0 ? 2 * M_PI / exact.wavenumber(within) *
                                                   std::pow(n_points, 1.0 / dim) /
                                                   std::pow(run.domain.measure(), 1.0 / dim)
                                             : std::numeric_limits<double>::quiet_NaN();
        accuracy.new_row()
            .add(record.label)
            .add(record.n_unknowns[k])
            .add(h[k])
            .add(within)
            .add(unknowns_per_wavelength);
      }

      std::vector<std::vector<double>> rates;
      for (unsigned int m = 0; m < n_modes; ++m)
      {
        std::vector<double> error;
        for (const double ratio : record.ratios[m])
          error.push_back(std::abs(ratio - 1.0));
        rates.push_back(observed_rates(h, error));
        for (std::size_t k = 0; k < h.size(); ++k)
          table.new_row()
              .add(record.label)
              .add(record.n_unknowns[k])
              .add(h[k])
              .add(m + 1)
              .add(record.ratios[m][k])
              .add(error[k])
              .add(rates[m][k]);
        if (m == 0)
          slopes.anchor_at(h.front(), error.front());
      }
      summary << "| " << record.label << " | " << record.n_unknowns.back() << " | "
              << error_text(record.ratios[0].back()) << " | " << rate_text(rates[0].back()) << " | "
              << error_text(record.ratios[n_modes - 1].back()) << " | "
              << rate_text(rates[n_modes - 1].back()) << " | ";
      if (std::isnan(unknowns_per_wavelength))
        summary << "not reached |\n";
      else
        summary << std::fixed << std::setprecision(1) << (record.at_least.back() ? "<= " : "")
                << unknowns_per_wavelength << " |\n"
                << std::defaultfloat;

      for (const unsigned int m : {1u, n_modes})
      {
        plot.curve("frequency-convergence.csv",
                   "\"h\":(strcol(\"method\") eq \"" + record.label + "\" && column(\"mode\") == " +
                       std::to_string(m) + " ? column(\"error\") : 1/0)",
                   m == 1 ? "with linespoints linewidth 2" : "with linespoints dashtype 2",
                   record.label + ", mode " + std::to_string(m));
        if (n_modes == 1)
          break;
      }
      if (record.polynomial_degree > 0)
        slopes.add(2.0 * record.polynomial_degree);
    }
    slopes.draw(plot);

    StudyOutput output;
    output.files = {{"frequency-convergence.csv", table.str()},
                    {"frequency-accuracy.csv", accuracy.str()},
                    {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

  /// How many of the lowest modes are identified in 2D and 3D: all of them up to
  /// `largest_dense_problem` unknowns (dense), `partial_modes` above (ARPACK).
  static constexpr unsigned int identified_modes = 400;
  static constexpr unsigned int largest_dense_problem = 400;
  static constexpr unsigned int partial_modes = 100;

  std::vector<unsigned int> resolutions;
  unsigned int n_modes = 4;
};
} // namespace

SPHFEM_REGISTER_STUDY(FrequencyConvergenceStudy,
                      "frequency-convergence",
                      "omega_h/omega of the first modes for a list of resolutions, with rates and "
                      "the unknowns per wavelength needed for 1% error")
} // namespace sphfem

#include "spectrum_record.h"

#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/field_output.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/number_text.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/studies/eigenvalue_counts.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>
#include <sphfem/studies/mode_shape_output.h>
#include <sphfem/studies/parallel_tasks.h>
#include <sphfem/studies/reference_shapes.h>
#include <sphfem/studies/spectrum_atlas.h>
#include <sphfem/studies/spectrum_verdict.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <iomanip>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <tuple>
#include <utility>
#include <vector>

#include <unistd.h>

namespace sphfem
{
namespace
{
/// The first letters of the branches of a spectrum's physical modes (P and S of an elastic
/// box, S and A of the Rayleigh-Lamb families), in order of appearance.
std::vector<std::string> branch_groups(const FrequencyRatioSpectrum& spectrum)
{
  std::vector<std::string> groups;
  for (const SpectrumMode& mode : spectrum.modes)
    if (!mode.spurious && !mode.branch.empty() &&
        std::find(groups.begin(), groups.end(), mode.branch.substr(0, 1)) == groups.end())
      groups.push_back(mode.branch.substr(0, 1));
  return groups;
}

/// Which modes a spectrum is computed for.
enum class EigenSolver
{
  dense,
  arpack,
  automatic
};

const SelectionTable<EigenSolver>& eigen_solver_names()
{
  static const SelectionTable<EigenSolver> names{{"dense", EigenSolver::dense},
                                                 {"arpack", EigenSolver::arpack},
                                                 {"auto", EigenSolver::automatic}};
  return names;
}

const SelectionTable<HighestEigenvalueMethod>& highest_eigenvalue_names()
{
  static const SelectionTable<HighestEigenvalueMethod> names{
      {"iteration", HighestEigenvalueMethod::iteration},
      {"bound", HighestEigenvalueMethod::bound},
      {"auto", HighestEigenvalueMethod::automatic}};
  return names;
}

/// What a configuration's dt_crit is, for spectrum-summary.csv.
std::string dt_crit_status(const std::optional<HighestEigenvalue>& highest)
{
  if (!highest)
    return "exact";
  if (highest->is_upper_bound)
    return "lower bound";
  return highest->converged ? "converged" : "estimate";
}

/// Whether modes are matched to exact shapes.
const SelectionTable<bool>& ordering_names()
{
  static const SelectionTable<bool> names{{"sorted", false}, {"matched", true}};
  return names;
}

/// Where no closed form is known: the lowest frequencies of one configuration refined until
/// they settle, which the others are compared with.
struct ReferenceRecord
{
  std::string label;
  struct Level
  {
    unsigned int resolution;
    unsigned int unknowns;
    std::vector<double> wavenumbers;
    /// From the third resolution on: each wavenumber extrapolated (Richardson) with the rate
    /// it shows over the last three, and that rate (of the first mode); empty, NaN before.
    std::vector<double> extrapolated;
    double rate = std::numeric_limits<double>::quiet_NaN();
    /// The largest relative change of the extrapolated wavenumbers from the level before (NaN
    /// until there are two).
    double change = std::numeric_limits<double>::quiet_NaN();
  };
  std::vector<Level> levels;
  bool converged = false;
};

/// The most configurations spectrum.gp draws side by side; beyond, swept ones are left to the
/// atlas.
constexpr std::size_t most_curves = 16;

/// The `spectrum` study: omega_h / omega_n of every mode of every method on the same domain,
/// written to spectrum.csv (the contract other tools read), with the figures of each
/// spectrum in spectrum-summary.csv, a plot, and the first mode shapes.
template <int dim>
class SpectrumStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(
        prm, "Mode ordering", "sorted", ordering_names().pattern(),
        "sorted: mode n is the n-th eigenvalue in increasing Re(lambda) (the seed's reading), "
        "compared with the n-th exact eigenvalue counted with its multiplicity; matched: each "
        "computed mode is identified with an exact mode (in 2D and 3D a cluster of exact modes "
        "of equal eigenvalue) by its eigenvector against the exact shapes, so that spurious "
        "modes are named as such instead of shifting every later mode. spectrum.csv then has "
        "two more columns, mac and spurious. Not where no exact shapes are known (the "
        "L-shape).");
    declare_entry(
        prm, "Minimum MAC", "0.5", dealii::Patterns::Double(0.0, 1.0),
        "matched ordering: a mode whose largest MAC (share in the span of a cluster's exact "
        "shapes) is below this is spurious.");
    declare_entry(
        prm, "Spurious frequency ratio", "0.1", dealii::Patterns::Double(0.0, 1.0),
        "matched ordering: a mode below this fraction of its exact frequency (less than its "
        "square of the exact strain energy), or with Re(lambda) < 0, is a spurious "
        "zero-energy mode.");
    declare_entry(
        prm, "Eigen solver", "auto", eigen_solver_names().pattern(),
        "dense: every eigenvalue by LAPACK (O(N^3), up to a few thousand unknowns; above " +
            std::to_string(largest_dense_problem) +
            " the log gives its memory and time, and one larger than the machine's memory is "
            "refused); arpack: "
            "'Number of modes' of them by ARPACK in shift-invert mode with a sparse direct "
            "factorisation, and the highest one for dt_crit by ARPACK's Lanczos or Arnoldi "
            "iteration in regular mode; auto: dense up to " +
            std::to_string(largest_dense_problem) + " unknowns, arpack above.");
    declare_entry(
        prm, "Highest eigenvalue", "auto", highest_eigenvalue_names().pattern(),
        "arpack: how the highest eigenvalue, and from it dt_crit, is found. iteration: ARPACK's "
        "Lanczos or Arnoldi iteration in regular mode (and a shift-invert step just above the "
        "upper bound) until it is pinned down to 1e-7, within a budget; on a fine mesh it can "
        "cost more than the lowest modes. bound: the upper bound of every eigenvalue from the "
        "matrices alone (the largest element eigenvalue of a finite element mesh, after Irons "
        "and Treharne, or Gershgorin's), at no cost; dt_crit is then a stable step below the "
        "critical one, printed as dt_crit >=. auto: iteration up to " +
            std::to_string(HighestEigenvalue::automatic_iteration_size) +
            " unknowns; above, where the iteration needs no solve with the mass matrix, three "
            "restarts of it (one for a non-symmetric operator), and the bound where they do not "
            "pin the eigenvalue down.");
    declare_entry(prm, "Number of modes", "20", dealii::Patterns::Integer(1),
                  "arpack: how many modes to compute (the lowest ones, or those nearest 'Target "
                  "frequency'); modes not computed are absent from spectrum.csv.");
    declare_entry(
        prm, "Target frequency", "0", dealii::Patterns::Double(0.0),
        "arpack: 0 for the lowest modes, or the angular frequency omega (rad/s) whose nearest "
        "modes are wanted; then the mode numbers come from the matched ordering.");
    declare_entry(
        prm, "Time step ratios", "", dealii::Patterns::Anything(),
        "Comma-separated pairs 'a / b' of configuration labels: the summary reports "
        "dt_crit(a) / dt_crit(b), what a change of method (outlier removal, lumping) gains for "
        "the explicit time step; empty: none.");
    declare_entry(
        prm, "Reference configuration", "", dealii::Patterns::Anything(),
        "For a domain without a closed form (a cantilever, say): the label of a configuration "
        "that is refined, its resolution doubled from its own, its lowest 'Reference modes' "
        "frequencies extrapolated from the last three resolutions (Richardson, with the rate "
        "each shows: a corner singularity lowers it below 2p), until the extrapolated ones "
        "change by less than 'Reference tolerance' (relative) from one resolution to the next; "
        "every configuration is then compared with them (sorted ordering), and "
        "spectrum-reference.csv lists each resolution; on one rank each reference mode is also "
        "found among every configuration's modes by its shape (largest MAC, in "
        "spectrum-reference-matches.csv). Empty: none.");
    declare_entry(prm, "Reference modes", "6", dealii::Patterns::Integer(1, 200),
                  "How many of the lowest frequencies the reference converges.");
    declare_entry(prm, "Reference tolerance", "1e-6", PositiveDouble(),
                  "The relative change of every reference frequency between two resolutions "
                  "below which the reference has converged.");
    declare_entry(prm, "Reference unknowns", "2000000", dealii::Patterns::Integer(1000),
                  "The largest problem the reference is refined to; a reference not converged "
                  "by then is used as it is, with a warning and its last change reported.");
    declare_entry(
        prm, "Frequency estimates", "", dealii::Patterns::Anything(),
        "Estimates of the lowest angular frequency omega_1 (rad/s) printed beside the reference "
        "or the exact one in the summary, 'name: expression' separated by ';', each an "
        "expression of the constants (pi, L, L_2, L_3, rho, T or E, nu, lambda, mu), e.g. "
        "'Euler-Bernoulli: (1.8751/L)^2*L_2*sqrt(E/(12*rho*(1-nu^2)))'. Empty: none.");
    declare_entry(
        prm, "Baseline configuration", "", dealii::Patterns::Anything(),
        "A label of 'Methods' (swept or not; lumped FE_Q(1), say) that every other configuration "
        "is judged against: verdict.csv and a table in the summary give, per configuration, the "
        "fractions of its modes within 1% and 5% of exact, the first mode off by more than 1%, "
        "and its dt_crit over that of the baseline's configuration with as many modes (the same "
        "nodes), and call it competitive where it has at least the baseline's fraction within "
        "1% and at least its dt_crit. In the atlas of swept configurations (spectrum-atlas.png, "
        "drawn whenever a configuration is swept) the baseline is a marked row of each panel. "
        "Empty: no verdict.");
    declare_entry(prm, "Mode shapes", "0", dealii::Patterns::Integer(0, 36),
                  "How many of the first modes of every configuration to write: as VTU for "
                  "ParaView (modes-<label>.vtu, or .pvtu with one piece per rank under MPI) and "
                  "as a contact sheet modes-<label>.png (0: none).");
  }

  /// The largest problem `auto` solves densely.
  static constexpr unsigned int largest_dense_problem = 2500;

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    matched = ordering_names().value(prm.get("Mode ordering"));
    matching.minimum_mac = prm.get_double("Minimum MAC");
    matching.spurious_frequency_ratio = prm.get_double("Spurious frequency ratio");
    solver = eigen_solver_names().value(prm.get("Eigen solver"));
    highest_method = highest_eigenvalue_names().value(prm.get("Highest eigenvalue"));
    n_wanted = prm.get_integer("Number of modes");
    target_frequency = prm.get_double("Target frequency");
    n_mode_shapes = prm.get_integer("Mode shapes");
    reference_label = dealii::Utilities::trim(prm.get("Reference configuration"));
    baseline_label = dealii::Utilities::trim(prm.get("Baseline configuration"));
    reference_modes = prm.get_integer("Reference modes");
    reference_tolerance = prm.get_double("Reference tolerance");
    reference_unknowns = prm.get_integer("Reference unknowns");
    estimates.clear();
    for (const auto& item :
         dealii::Utilities::split_string_list(prm.get("Frequency estimates"), ';'))
    {
      const auto colon = item.find(':');
      if (colon == std::string::npos || dealii::Utilities::trim(item.substr(0, colon)).empty())
        throw InputError("entry 'Frequency estimates': '" + item + "' is not 'name: expression'");
      estimates.emplace_back(dealii::Utilities::trim(item.substr(0, colon)),
                             dealii::Utilities::trim(item.substr(colon + 1)));
    }
    time_step_ratios.clear();
    for (const auto& pair : dealii::Utilities::split_string_list(prm.get("Time step ratios")))
    {
      const auto labels = dealii::Utilities::split_string_list(pair, '/');
      if (labels.size() != 2 || labels[0].empty() || labels[1].empty())
        throw InputError("entry 'Time step ratios': '" + pair +
                         "' is not a pair of configuration labels 'a / b'");
      time_step_ratios.emplace_back(labels[0], labels[1]);
    }
    if (target_frequency > 0.0 && !matched)
      throw InputError(
          "entry 'Target frequency' = " + prm.get("Target frequency") +
          " needs 'Mode ordering = matched': the number of a mode found near a target is "
          "known only from its shape");
  }

  bool takes_prestress() const override { return true; }

  void check(const RunDescription<dim>& run) const override
  {
    for (const auto& pair : time_step_ratios)
      for (const std::string& label : {pair.first, pair.second})
        if (std::none_of(run.methods.begin(), run.methods.end(),
                         [&](const auto& configuration) { return configuration.label == label; }))
          throw InputError("entry 'Time step ratios': '" + label +
                           "' is not a configuration of 'Methods'");
    if (!reference_label.empty())
    {
      if (std::none_of(run.methods.begin(), run.methods.end(), [&](const auto& configuration) {
            return configuration.label == reference_label;
          }))
        throw InputError("entry 'Reference configuration': '" + reference_label +
                         "' is not a configuration of 'Methods'");
      if (run.domain.exact_spectrum().n_known_modes() > 0)
        throw InputError("entry 'Reference configuration' = " + reference_label +
                         ": this domain has exact frequencies (" + run.domain.description() +
                         "); a reference is for a domain without a closed form");
      if (matched)
        throw InputError("entry 'Reference configuration' = " + reference_label +
                         " compares with frequencies, not shapes: it needs 'Mode ordering = "
                         "sorted'");
    }
    if (!baseline_label.empty())
    {
      if (std::none_of(run.methods.begin(), run.methods.end(), [&](const auto& configuration) {
            return configuration.base_label == baseline_label;
          }))
        throw InputError("entry 'Baseline configuration': '" + baseline_label +
                         "' is not a label of 'Methods'" +
                         (run.skipped.empty() ? "" : " with a configuration that is not skipped"));
      if (run.domain.exact_spectrum().n_known_modes() == 0 && reference_label.empty())
        throw InputError("entry 'Baseline configuration' = " + baseline_label +
                         ": the verdict compares with exact frequencies, and none are known for "
                         "this domain; set 'Reference configuration'");
    }
    for (const auto& [name, expression] : estimates)
      parse_expression(expression, run.domain, "Frequency estimates/" + name);
    if (matched && !run.domain.exact_spectrum().has_shapes())
      throw InputError("entry 'Mode ordering' = matched needs the exact mode shapes, and no "
                       "closed form is known for this domain (" +
                       run.domain.description() + "); use sorted");
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    std::optional<ReferenceRecord> reference;
    std::optional<ExactSpectrum<dim>> reference_spectrum;
    std::optional<ReferenceShapes<dim>> reference_shapes;
    if (!reference_label.empty())
    {
      for (const auto& configuration : run.methods)
        if (configuration.label == reference_label)
          reference = for_configuration(run, configuration, [&] {
            return converge_reference(run, configuration, log, reference_shapes);
          });
      const auto& finest = reference->levels.back();
      reference_spectrum = ExactSpectrum<dim>::reference(
          finest.extrapolated.empty() ? finest.wavenumbers : finest.extrapolated,
          run.domain.exact_spectrum().n_rigid_modes());
    }
    const ExactSpectrum<dim>& exact =
        reference_spectrum ? *reference_spectrum : run.domain.exact_spectrum();
    const ParallelPlan plan = plan_for_configurations(run);
    if (run.methods.size() > 1)
      log.message("spectrum: " + plan.description);
    std::vector<std::optional<SpectrumRecord>> computed(run.methods.size());
    // Why a configuration of a sweep was skipped while it was computed (with 'Skip invalid
    // combinations'); empty for the others.
    std::vector<std::string> skipped(run.methods.size());
    log.begin("spectrum", run.methods.size());
    const auto task = [&](const unsigned int c) {
      const auto& configuration = run.methods[c];
      // The exact spectrum extends its caches as it is queried: a copy per thread.
      std::optional<ExactSpectrum<dim>> own;
      if (plan.threads > 1)
        own.emplace(exact);
      const auto work = [&] {
        return compute(run, configuration, own ? *own : exact,
                       reference_shapes ? &*reference_shapes : nullptr, log);
      };
      if (!run.skip_invalid_combinations || configuration.swept.empty())
        computed[c] = for_configuration(run, configuration, work);
      else
        try
        {
          computed[c] = work();
        }
        catch (const InputError& error)
        {
          skipped[c] = error.what();
        }
    };
    const auto done = [&](const unsigned int c) {
      if (!computed[c])
      {
        log.step_done(run.methods[c].label + ": skipped: " + skipped[c]);
        return;
      }
      log.step_done(progress_line(*computed[c]));
      for (const auto& warning : warnings(*computed[c]))
        log.warning(warning);
    };
    if (plan.across_ranks)
      run_tasks_across_ranks(
          run.methods.size(),
          [&](const unsigned int c) {
            task(c);
            // This configuration's stages, "spectrum/<label>" and its parts.
            const std::string stage = "spectrum/" + run.methods[c].label;
            ConfigurationResult result{computed[c], skipped[c], {}};
            for (const auto& [name, seconds] : log.wall_times())
              if (name == stage || name.rfind(stage + "/", 0) == 0)
                result.times[name] = seconds;
            return pack_configuration_result(result);
          },
          [&](const unsigned int c, const std::string& bytes, const bool computed_here) {
            if (!computed_here)
            {
              ConfigurationResult result =
                  unpack_configuration_result(bytes, run.domain.wave_speed(), exact.wavenumber(1));
              computed[c] = std::move(result.record);
              skipped[c] = result.skipped;
              for (const auto& [name, seconds] : result.times)
                log.add_time(name, seconds);
            }
            done(c);
          });
    else
      run_tasks(run.methods.size(), plan, task, done);
    std::vector<SpectrumRecord> records;
    for (auto& record : computed)
      if (record)
        records.push_back(std::move(*record));
    if (records.empty())
      throw InputError(run.parameter_file + ": every configuration was skipped; the first, '" +
                       run.methods.front().label + "': " + skipped.front());
    StudyOutput output = render(run, exact, records, reference);
    add_skipped(run, skipped, output);
    add_atlas_and_verdict(records, output);
    return output;
  }

private:
  /// The configurations skipped while they were computed, in the summary.
  static void add_skipped(const RunDescription<dim>& run,
                          const std::vector<std::string>& skipped,
                          StudyOutput& output)
  {
    std::string table;
    for (std::size_t c = 0; c < skipped.size(); ++c)
      if (!skipped[c].empty())
        table += "| " + run.methods[c].label + " | " + skipped[c] + " |\n";
    if (!table.empty())
      output.summary += "\nSkipped while computed (`Skip invalid combinations`):\n\n| "
                        "configuration | reason |\n|---|---|\n" +
                        table;
  }

  /// The atlas of the swept configurations and, with a baseline, the verdict.
  void add_atlas_and_verdict(const std::vector<SpectrumRecord>& records, StudyOutput& output) const
  {
    std::vector<SpectrumDigest> digests;
    for (const SpectrumRecord& record : records)
      digests.push_back({record.label, record.base_label, record.swept, record.spectrum,
                         record.figures.counts, record.figures.critical_time_step(),
                         record.dt_crit_is_lower_bound()});
    const std::vector<ResultFile> atlas = spectrum_atlas(digests, baseline_label, matched);
    if (!atlas.empty())
    {
      output.summary +=
          "\n### The atlas of the sweeps\n\nomega_h / omega of every mode of every swept "
          "configuration as a colour on one scale (white within 1% of exact, blue below, red "
          "above), against n / N across and the values of the sweep's first entry up; one panel "
          "per label and values of the other swept entries" +
          std::string(baseline_label.empty()
                          ? ""
                          : ", the baseline with as many modes as a marked row at the bottom") +
          ". The second map gives the complex, negative-real and near-zero modes" +
          (matched ? std::string(" and the spurious ones") : std::string()) +
          " of each, as counts and fractions of N. Data: "
          "[spectrum-atlas.csv](spectrum-atlas.csv).\n";
      output.add_files(atlas);
    }
    if (!baseline_label.empty())
    {
      const std::vector<Verdict> verdicts = spectrum_verdicts(digests, baseline_label);
      output.summary += verdict_section(verdicts, baseline_label);
      output.files.push_back(verdict_table(verdicts));
    }
  }

  /// The lowest `reference_modes` wavenumbers of the configuration at its resolution, doubled
  /// until they change by less than the tolerance or the problem would outgrow the limit.
  /// On one rank the finest level's mode shapes go to `shapes`, for identifying the other
  /// configurations' modes.
  ReferenceRecord converge_reference(const RunDescription<dim>& run,
                                     const MethodConfiguration<dim>& configuration,
                                     RunLog& log,
                                     std::optional<ReferenceShapes<dim>>& shapes) const
  {
    const Domain<dim>& domain = run.domain;
    const unsigned int n_rigid = domain.exact_spectrum().n_rigid_modes();
    ReferenceRecord reference{configuration.label, {}, false};
    const double k = dealii::numbers::PI / domain.characteristic_length();
    for (unsigned int n = configuration.method->resolution(domain);; n *= 2)
    {
      // This configuration's resolutions only: the others keep their own.
      domain.check_resolution(n, "Reference configuration");
      configuration.method->check_resolution(domain, n, "Reference configuration");
      const DiscreteProblem<dim> problem = [&] {
        const auto timing = log.stage("spectrum/reference " + configuration.label + "/assemble");
        return configuration.method->eigenproblem(domain, n);
      }();
      const auto timing = log.stage("spectrum/reference " + configuration.label + "/eigenvalues");
      const unsigned int wanted = reference_modes + n_rigid;
      const Eigenpairs pairs =
          problem.size() <= largest_dense_problem
              ? compute_eigenpairs(problem, false)
              : arpack_eigenpairs(problem, std::min(wanted, problem.size() - 3), -0.5 * k * k);
      const auto keep_shapes = [&] {
        if (parallel::n_ranks() > 1)
          return;
        // A dense level solved again with its vectors: solved with them from the start, its
        // lowest eigenvalues would move in the last digits LAPACK resolves (eps lambda_max).
        const Eigenpairs with_vectors =
            pairs.vectors.empty() ? compute_eigenpairs(problem, true) : Eigenpairs();
        const Eigenpairs& shaped = pairs.vectors.empty() ? with_vectors : pairs;
        std::vector<std::vector<double>> modes;
        for (unsigned int m = n_rigid; m < std::min<std::size_t>(wanted, shaped.values.size()); ++m)
        {
          modes.emplace_back();
          for (const auto& value : shaped.vectors[m])
            modes.back().push_back(value.real());
        }
        shapes.emplace(problem.coordinates, problem.components, std::move(modes));
      };

      ReferenceRecord::Level level;
      level.resolution = n;
      level.unknowns = problem.size();
      for (unsigned int m = n_rigid; m < std::min<std::size_t>(wanted, pairs.values.size()); ++m)
        level.wavenumbers.push_back(std::sqrt(std::max(pairs.values[m].real(), 0.0)));
      // Richardson extrapolation with each mode's observed ratio of successive differences:
      // a corner singularity (a clamped face meeting a free one) slows uniform refinement to
      // a rate below 2p, which the ratio measures.
      const std::size_t levels = reference.levels.size();
      if (levels >= 2)
      {
        const auto& coarse = reference.levels[levels - 2].wavenumbers;
        const auto& middle = reference.levels[levels - 1].wavenumbers;
        for (std::size_t m = 0; m < level.wavenumbers.size(); ++m)
        {
          const double near = middle[m] - level.wavenumbers[m], far = coarse[m] - middle[m];
          const double ratio = near != 0.0 ? far / near : 0.0;
          level.extrapolated.push_back(ratio > 1.0 ? level.wavenumbers[m] - near / (ratio - 1.0)
                                                   : level.wavenumbers[m]);
          if (m == 0 && ratio > 1.0)
            level.rate = std::log2(ratio);
        }
        const auto& previous = reference.levels.back().extrapolated;
        if (!previous.empty())
        {
          level.change = 0.0;
          for (std::size_t m = 0; m < std::min(previous.size(), level.extrapolated.size()); ++m)
            level.change =
                std::max(level.change, std::abs(level.extrapolated[m] / previous[m] - 1.0));
        }
      }
      reference.levels.push_back(level);
      std::ostringstream line;
      line << "reference " << configuration.label << " at resolution " << n << ", "
           << problem.size() << " unknowns: omega_1 = " << std::setprecision(10)
           << domain.wave_speed() * level.wavenumbers.front() << " rad/s";
      if (!level.extrapolated.empty())
        line << ", extrapolated " << domain.wave_speed() * level.extrapolated.front()
             << std::setprecision(3) << " (rate " << level.rate << ")";
      if (std::isfinite(level.change))
        line << ", change " << std::setprecision(3) << level.change;
      log.message(line.str());
      if (level.change < reference_tolerance)
      {
        reference.converged = true;
        keep_shapes();
        return reference;
      }
      if (problem.size() * std::pow(2.0, dim) > reference_unknowns)
      {
        log.warning("the reference " + configuration.label + " stops at " +
                    std::to_string(problem.size()) +
                    " unknowns ('Reference unknowns'), its last "
                    "change " +
                    (std::isfinite(level.change) ? printed(level.change) : "unknown") +
                    " above 'Reference tolerance'");
        keep_shapes();
        return reference;
      }
    }
  }

  /// Before a dense solve larger than `auto` would make: its size, memory and time in the log,
  /// or an InputError if it cannot fit in this machine's memory.
  static void announce_dense_solve(const std::string& label,
                                   const MatrixPair& problem,
                                   const bool with_vectors,
                                   RunLog& log)
  {
    const unsigned int n = problem.size();
    if (n <= largest_dense_problem)
      return;
    const DenseCost cost = dense_cost(n, problem.symmetric, with_vectors);
    const double gib = cost.bytes / (1024.0 * 1024.0 * 1024.0);
    const double memory = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    std::ostringstream size;
    size << std::setprecision(3) << "the dense eigenproblem of '" << label << "' has " << n
         << " unknowns and needs " << gib << " GiB";
    if (cost.bytes > memory)
      throw InputError(size.str() + ", more than this machine's " +
                       printed(memory / (1024.0 * 1024.0 * 1024.0)) +
                       " GiB; set 'Eigen solver = arpack' in 'subsection Study spectrum'");
    // A rate such as two cores sustain in LAPACK's blocked kernels: an order of magnitude.
    const double flops_per_second = 1e10;
    std::ostringstream line;
    line << std::setprecision(2) << size.str() << " and about " << cost.flops / flops_per_second
         << " s (" << cost.flops << " flops at 1e10 per second)";
    log.message(line.str());
  }

  SpectrumRecord compute(const RunDescription<dim>& run,
                         const MethodConfiguration<dim>& configuration,
                         const ExactSpectrum<dim>& exact,
                         const ReferenceShapes<dim>* reference_shapes,
                         RunLog& log) const
  {
    const std::string stage = "spectrum/" + configuration.label;
    const Domain<dim>& domain = run.domain;
    const DiscreteProblem<dim> problem = [&] {
      const auto timing = log.stage(stage + "/assemble");
      return configuration.method->eigenproblem(domain, configuration.method->resolution(domain));
    }();
    const auto timing = log.stage(stage + "/eigenvalues");
    const bool partial = solver == EigenSolver::arpack || (solver == EigenSolver::automatic &&
                                                           problem.size() > largest_dense_problem);
    const bool with_vectors = matched || n_mode_shapes > 0 || reference_shapes != nullptr;

    SpectrumRecord record{configuration.label,
                          configuration.method->description(domain),
                          {},
                          {},
                          std::nullopt,
                          {},
                          configuration.base_label,
                          configuration.swept,
                          {}};
    Eigenpairs pairs;
    if (!partial)
    {
      announce_dense_solve(configuration.label, problem, with_vectors, log);
      pairs = compute_eigenpairs(problem, with_vectors);
      const auto matching_time = log.stage(stage + "/eigenvalues/matching");
      record.spectrum = matched
                            ? matched_frequency_ratio_spectrum(exact, problem.coordinates,
                                                               problem.components, pairs, matching)
                            : frequency_ratio_spectrum(exact, pairs.values);
    }
    else
    {
      // ARPACK keeps its state in Fortran SAVE variables, and its reverse communication spans
      // the factorisation's solves and the probes: one sparse eigensolve at a time, while
      // other configurations assemble and solve densely beside it.
      static std::mutex sparse_eigensolves;
      const std::lock_guard<std::mutex> one_at_a_time(sparse_eigensolves);
      // Below every eigenvalue of a stable method for the lowest modes (a free body's rigid
      // mode is then among them), at (omega / c)^2 for a target.
      const double c = domain.wave_speed();
      const double k1 = std::isnan(exact.wavenumber(1))
                            ? dealii::numbers::PI / domain.characteristic_length()
                            : exact.wavenumber(1);
      const double shift =
          target_frequency > 0.0 ? std::pow(target_frequency / c, 2) : -0.5 * k1 * k1;
      const unsigned int n_rigid = exact.n_rigid_modes();
      const unsigned int total = problem.size() - n_rigid;
      const unsigned int wanted = std::min(n_wanted + n_rigid, problem.size() - 3);
      // Lanczos from one start vector resolves a repeated eigenvalue only through round-off,
      // and in 3D may return fewer copies than its multiplicity (a 6-fold one of the cube):
      // half again as many modes are computed and the wanted ones kept.
      const unsigned int computed =
          dim == 1 ? wanted : std::min(wanted + std::max(5u, wanted / 2), problem.size() - 3);
      ArpackOptions options;
      ArpackTimes times;
      options.times = &times;
      pairs = nearest(arpack_eigenpairs(problem, computed, shift, options), shift, wanted);
      // The parts of the eigenvalue stage, so that run.json shows where its time went.
      log.add_time(stage + "/eigenvalues/factorisation", times.factorisation);
      log.add_time(stage + "/eigenvalues/lowest modes", times.first_run);
      log.add_time(stage + "/eigenvalues/probes", times.probes);
      log.add_time(stage + "/eigenvalues/reruns", times.reruns);
      {
        const auto matching_time = log.stage(stage + "/eigenvalues/matching");
        record.spectrum =
            matched ? matched_frequency_ratio_spectrum(exact, problem.coordinates,
                                                       problem.components, pairs, matching, total)
                    : frequency_ratio_spectrum(exact, pairs.values, total);
      }
      const auto highest_time = log.stage(stage + "/eigenvalues/highest mode");
      record.highest = highest_eigenvalue(problem, highest_method);
    }
    record.figures = figures_of(record, domain.wave_speed(), exact.wavenumber(1));
    if (reference_shapes)
      record.reference_matches =
          reference_matches(*reference_shapes, exact, problem, pairs, record.spectrum);
    if (n_mode_shapes > 0)
      record.mode_shape_files = mode_shapes(configuration.label, problem, pairs, record.spectrum);
    return record;
  }

  /// Each of the reference's modes, sampled at the problem's unknowns, against every computed
  /// mode: the one of largest MAC |phi . psi|^2 / (|phi|^2 |psi|^2), psi its eigenvector's real
  /// part.
  static std::vector<ReferenceMatch> reference_matches(const ReferenceShapes<dim>& shapes,
                                                       const ExactSpectrum<dim>& exact,
                                                       const DiscreteProblem<dim>& problem,
                                                       const Eigenpairs& pairs,
                                                       const FrequencyRatioSpectrum& spectrum)
  {
    const Eigen::MatrixXd sampled = shapes.sampled(problem.coordinates, problem.components);
    std::vector<ReferenceMatch> best(shapes.n_modes());
    for (unsigned int m = 0; m < shapes.n_modes(); ++m)
      best[m] = {m + 1, 0, std::numeric_limits<double>::quiet_NaN(), -1.0};
    Eigen::VectorXd psi;
    for (std::size_t k = 0; k < spectrum.modes.size(); ++k)
    {
      const auto& vector = pairs.vectors[spectrum.eigenpair_of_mode[k]];
      psi.resize(vector.size());
      for (std::size_t i = 0; i < vector.size(); ++i)
        psi[i] = vector[i].real();
      const double psi_norm = psi.squaredNorm();
      for (unsigned int m = 0; m < shapes.n_modes(); ++m)
      {
        const double norms = sampled.col(m).squaredNorm() * psi_norm;
        const double mac = norms > 0.0 ? std::pow(sampled.col(m).dot(psi), 2) / norms : 0.0;
        if (mac > best[m].mac)
          best[m] = {m + 1, spectrum.modes[k].n,
                     std::sqrt(std::max(spectrum.modes[k].lambda.real(), 0.0)) /
                         exact.wavenumber(m + 1),
                     mac};
      }
    }
    std::vector<ReferenceMatch> matches;
    for (const ReferenceMatch& match : best)
      if (match.n > 0)
        matches.push_back(match);
    return matches;
  }

  /// The `count` pairs nearest `shift`, in increasing real part.
  static Eigenpairs nearest(const Eigenpairs& pairs, const double shift, const unsigned int count)
  {
    if (pairs.values.size() <= count)
      return pairs;
    std::vector<unsigned int> order(pairs.values.size());
    for (unsigned int k = 0; k < order.size(); ++k)
      order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
      return std::abs(pairs.values[a] - shift) < std::abs(pairs.values[b] - shift);
    });
    order.resize(count);
    std::sort(order.begin(), order.end());
    Eigenpairs kept;
    for (const unsigned int k : order)
    {
      kept.values.push_back(pairs.values[k]);
      kept.vectors.push_back(pairs.vectors[k]);
    }
    return kept;
  }

  /// The first physical modes (in the matched ordering) or the lowest ones, each scaled to a
  /// largest value of 1, as VTU and as a contact sheet.
  std::vector<ResultFile> mode_shapes(const std::string& label,
                                      const DiscreteProblem<dim>& problem,
                                      const Eigenpairs& pairs,
                                      const FrequencyRatioSpectrum& spectrum) const
  {
    std::vector<Field> fields;
    for (std::size_t m = 0; m < spectrum.modes.size() && fields.size() < n_mode_shapes; ++m)
    {
      const SpectrumMode& mode = spectrum.modes[m];
      if (mode.spurious)
        continue;
      const auto& vector = pairs.vectors[spectrum.eigenpair_of_mode[m]];
      double largest = 0.0;
      for (const auto& value : vector)
        if (std::abs(value.real()) > std::abs(largest))
          largest = value.real();
      std::ostringstream name;
      name << "mode_" << mode.n;
      std::ostringstream caption;
      caption << "mode " << mode.n << (mode.branch.empty() ? "" : " (" + mode.branch + ")")
              << ", omega_h / omega = " << std::fixed << std::setprecision(4) << mode.omega_ratio;
      Field field{name.str(), {}, caption.str()};
      for (const auto& value : vector)
        field.values.push_back(largest != 0.0 ? value.real() / largest : 0.0);
      fields.push_back(std::move(field));
    }
    std::vector<ResultFile> files;
    if (problem.field_output)
      files = problem.field_output->vtu("modes-" + label, fields);
    std::vector<ResultFile> sheet;
    if constexpr (dim > 1)
      if (problem.n_components > 1)
        sheet = deformed_sheet<dim>("modes-" + label, label + ": the first mode shapes",
                                    problem.coordinates, problem.components, fields);
    if (sheet.empty())
      sheet = contact_sheet<dim>("modes-" + label, label + ": the first mode shapes",
                                 problem.coordinates, fields);
    files.insert(files.end(), sheet.begin(), sheet.end());
    return files;
  }

  std::string progress_line(const SpectrumRecord& record) const
  {
    const FrequencyRatioSpectrum& spectrum = record.spectrum;
    const unsigned int N = spectrum.total_modes;
    std::ostringstream line;
    line << record.label << " (" << record.description << "): ";
    if (spectrum.n_modes() < N)
      line << spectrum.n_modes() << " of ";
    line << N << " modes, dt_crit " << (record.dt_crit_is_lower_bound() ? ">= " : "")
         << std::setprecision(4) << record.figures.critical_time_step() << ", "
         << record.figures.counts.complex / 2 << " complex pairs, "
         << record.figures.counts.negative_real << " with Re(lambda) < 0, "
         << record.figures.counts.near_zero << " near-zero";
    if (record.figures.counts.soft > 0)
      line << " (" << record.figures.counts.zero_energy << " zero-energy, "
           << record.figures.counts.soft << " soft)";
    if (matched)
      line << ", " << record.figures.spurious << " spurious";
    const auto& rigid = spectrum.rigid_mode_lambdas;
    if (rigid.size() == 1)
      line << "; rigid-body mode lambda = " << rigid[0].real() << " skipped";
    else if (!rigid.empty())
    {
      double largest = 0.0;
      for (const auto& lambda : rigid)
        largest = std::max(largest, std::abs(lambda));
      line << "; " << rigid.size() << " rigid-body modes, |lambda| <= " << largest << ", skipped";
    }
    return line.str();
  }

  std::vector<std::string> warnings(const SpectrumRecord& record) const
  {
    // A bound is what was asked for, and its dt_crit is stable: the summary gives its margin.
    if (!record.highest || record.highest->converged || record.dt_crit_is_lower_bound())
      return {};
    std::ostringstream line;
    line << record.label << ": the highest eigenvalue " << std::setprecision(10)
         << std::abs(record.highest->value) << " is pinned down only to " << std::setprecision(3)
         << record.highest->error_bound << " (relative "
         << record.highest->error_bound / std::abs(record.highest->value)
         << "); every eigenvalue is below " << std::setprecision(10) << record.highest->upper_bound
         << ", so dt_crit >= " << 2.0 / (std::sqrt(record.highest->upper_bound)) << " L / c";
    return {line.str()};
  }

  StudyOutput render(const RunDescription<dim>& run,
                     const ExactSpectrum<dim>& exact,
                     const std::vector<SpectrumRecord>& records,
                     const std::optional<ReferenceRecord>& reference) const
  {
    const bool with_branches = exact.has_branches();
    std::vector<std::string> columns = {"method",      "n",         "N",        "n_over_N",
                                        "omega_ratio", "lambda_re", "lambda_im"};
    if (matched)
      columns.insert(columns.end(), {"mac", "spurious"});
    if (with_branches)
      columns.push_back("branch");
    CsvTable table(columns);
    CsvTable figures_table({"method", "N", "computed", "omega_max", "dt_crit", "complex",
                            "negative_real", "near_zero", "spurious", "within_1pct", "within_10pct",
                            "outliers", "zero_energy", "soft", "dt_crit_status"});
    std::ostringstream summary;
    summary
        << "## Spectrum (" << (matched ? "matched" : "sorted") << " ordering)\n\n"
        << "First what decides whether a time integrator can use the operator: the complex "
           "eigenvalues, those with Re(lambda) < 0, and the near-zero-energy ones (real, "
           "lambda below a tenth of the lowest exact one: the hourglass modes of a particle "
           "operator); the zero-energy ones (|lambda| below 1e-10 of the largest, the "
           "rigid-body modes set apart) and the soft ones (below 1e-3 of the largest and "
           "below half the lowest exact one, zero-energy ones included). omega_max = c sqrt(max "
           "|lambda|) and dt_crit = 2 / omega_max, the "
           "stability limit of the central-difference scheme; the last two columns are the "
           "fractions of the computed modes within 1% and 10% of exact"
        << (matched ? ", spurious ones not counted"
                    : "; spurious modes are identified in the matched ordering only")
        << ". Outliers are the frequencies far above the bulk (Cottrell et al. 2006): modes "
           "whose omega_h / omega - 1 exceeds both 1% and twice the largest error of the "
           "modes with n / N <= 0.9 (circled in the plot; counted only for a whole "
           "spectrum). Data: [spectrum.csv](spectrum.csv), "
           "[spectrum-summary.csv](spectrum-summary.csv).\n\n";
    if (reference)
      summary << reference_section(run, *reference) << reference_matches_section(records);
    else if (exact.n_known_modes() < std::numeric_limits<unsigned int>::max())
      summary << "No closed form is known for this domain: the exact eigenvalues are the "
              << exact.n_known_modes()
              << " reference values of the literature (omega_ratio is nan beyond them), and the "
                 "ordering is sorted, since there are no exact shapes to match.\n\n";
    if (!estimates.empty())
      summary << estimates_section(run, exact);
    summary << "| method | modes | complex | Re(lambda) < 0 | near-zero | zero-energy | soft | "
               "spurious | omega_max | dt_crit | within 1% | within 10% | outliers |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";

    GnuplotScript plot("spectrum", "Numerical spectra: omega_h / omega against n / N");
    plot.set("set xlabel \"n / N\"").set("set ylabel \"omega_h / omega\"").set("set xrange [0:1]");
    plot.function("1", "with lines dashtype 2 linecolor rgb \"black\"", "exact");

    StudyOutput output;
    std::vector<std::string> notes;
    // The rows of spectrum.csv holding each configuration's outliers, and their condition.
    std::vector<std::tuple<std::size_t, std::size_t, std::string>> outlier_rows;
    const bool swept_drawn = records.size() <= most_curves;
    std::size_t first_row = 0;
    // With branches, each drawn configuration's colour: the linetype of its place among them.
    unsigned int n_drawn = 0;
    for (const SpectrumRecord& record : records)
    {
      const FrequencyRatioSpectrum& spectrum = record.spectrum;
      // This configuration's rows of spectrum.csv, which its curves read.
      const std::size_t first = first_row, last = first_row + spectrum.modes.size() - 1;
      first_row += spectrum.modes.size();
      const bool drawn = !spectrum.modes.empty() && (swept_drawn || record.swept.empty());
      const unsigned int N = spectrum.total_modes;
      for (const SpectrumMode& mode : spectrum.modes)
      {
        table.new_row()
            .add(record.label)
            .add(mode.n)
            .add(N)
            .add(double(mode.n) / N)
            .add(mode.omega_ratio)
            .add(mode.lambda.real())
            .add(mode.lambda.imag());
        if (matched)
          table.add(mode.mac).add(static_cast<unsigned int>(mode.spurious));
        if (with_branches)
          table.add(mode.branch);
      }

      const SpectrumFigures& figures = record.figures;
      figures_table.new_row()
          .add(record.label)
          .add(N)
          .add(spectrum.n_modes())
          .add(figures.omega_max)
          .add(figures.critical_time_step())
          .add(figures.counts.complex)
          .add(figures.counts.negative_real)
          .add(figures.counts.near_zero);
      if (matched)
        figures_table.add(figures.spurious);
      else
        figures_table.add(std::string());
      figures_table.add(figures.within_1_percent).add(figures.within_10_percent);
      const bool whole = !std::isnan(figures.outlier_threshold);
      if (whole)
        figures_table.add(figures.outliers);
      else
        figures_table.add(std::string());
      figures_table.add(figures.counts.zero_energy)
          .add(figures.counts.soft)
          .add(dt_crit_status(record.highest));

      summary << std::setprecision(4) << "| " << record.label << " | "
              << (spectrum.n_modes() < N ? std::to_string(spectrum.n_modes()) + " of "
                                         : std::string())
              << N << " | " << figures.counts.complex << " | " << figures.counts.negative_real
              << " | " << figures.counts.near_zero << " | " << figures.counts.zero_energy << " | "
              << figures.counts.soft << " | "
              << (matched ? std::to_string(figures.spurious) : std::string("-")) << " | "
              << figures.omega_max << " | " << (record.dt_crit_is_lower_bound() ? ">= " : "")
              << figures.critical_time_step() << " | " << std::setprecision(3)
              << 100 * figures.within_1_percent << "% | " << 100 * figures.within_10_percent
              << "% | " << (whole ? std::to_string(figures.outliers) : std::string("-")) << " |\n";
      if (figures.outliers > 0 && drawn)
        outlier_rows.emplace_back(first, last,
                                  "column(\"omega_ratio\") > " +
                                      csv_number(figures.outlier_threshold) +
                                      (matched ? " && column(\"spurious\") == 0" : ""));
      if (record.dt_crit_is_lower_bound())
      {
        const HighestEigenvalue& highest = *record.highest;
        const double lower = highest.upper_bound - highest.error_bound;
        std::ostringstream note;
        note << record.label << ": every eigenvalue is below " << std::setprecision(10)
             << highest.upper_bound << " (" << highest.method << ")";
        if (lower > 0.0)
          note << " and the largest is above " << lower
               << " (the iteration's Ritz value or the diagonal's quotients), so dt_crit = "
               << std::setprecision(4) << figures.critical_time_step()
               << " is a stable step below the critical one by at most " << std::setprecision(3)
               << 100 * (1 - std::sqrt(lower / highest.upper_bound)) << "%";
        else
          note << ", so dt_crit = " << std::setprecision(4) << figures.critical_time_step()
               << " is a stable step";
        note << "; 'Highest eigenvalue = iteration' pins it down";
        notes.push_back(note.str());
      }
      else if (record.highest)
      {
        std::ostringstream note;
        note << record.label << ": highest eigenvalue " << std::setprecision(10)
             << std::abs(record.highest->value) << " (" << record.highest->method
             << "), error bound " << std::setprecision(3) << record.highest->error_bound
             << "; upper bound " << std::setprecision(10) << record.highest->upper_bound
             << (record.highest->converged ? ""
                                           : ". Not pinned down to 1e-7: dt_crit is then "
                                             "only as good as this bound");
        notes.push_back(note.str());
      }

      const std::string physical = matched ? "(column(\"spurious\") == 0 ? "
                                             "column(\"omega_ratio\") : 1/0)"
                                           : "column(\"omega_ratio\")";
      if (drawn && !with_branches)
        plot.curve_of_rows("spectrum.csv", first, last, "\"n_over_N\":(" + physical + ")",
                           "with lines linewidth 2", record.label);
      else if (drawn)
      {
        // One set of points per branch (P and S; the Rayleigh-Lamb families S and A): the
        // branches interleave in n, so that a line through one would be cut at the other's.
        // A configuration keeps one colour; S points are dots, P and A ones triangles.
        ++n_drawn;
        for (const std::string& group : branch_groups(spectrum))
          plot.curve_of_rows(
              "spectrum.csv", first, last,
              "\"n_over_N\":(strcol(\"branch\")[1:1] eq \"" + group + "\" ? " + physical +
                  " : 1/0)",
              "with points linetype " + std::to_string(n_drawn) +
                  (group == "S" ? " pointtype 7 pointsize 0.4" : " pointtype 9 pointsize 0.55"),
              record.label + " " + group);
      }

      output.add_files(record.mode_shape_files);
    }
    // Last, so that the methods' curves keep their colours.
    for (std::size_t k = 0; k < outlier_rows.size(); ++k)
    {
      const auto& [first, last, condition] = outlier_rows[k];
      plot.curve_of_rows(
          "spectrum.csv", first, last,
          "\"n_over_N\":((" + condition + ") ? column(\"omega_ratio\") : 1/0)",
          "with points pointtype 6 pointsize 1.6 linewidth 1.5 linecolor rgb \"black\"",
          k == 0 ? "outliers" : "");
    }
    if (!swept_drawn &&
        std::any_of(records.begin(), records.end(),
                    [](const SpectrumRecord& record) { return !record.swept.empty(); }))
      summary << "\nWith more than " << most_curves
              << " configurations the plot draws only those not swept; the swept ones are in the "
                 "atlas below.\n";
    if (with_branches)
    {
      summary << "\nBy branch (P and S waves; the symmetric S and antisymmetric A families of "
                 "Rayleigh-Lamb modes), the physical modes and their fractions within 1% and "
                 "10% of exact:\n\n| method | branch | modes | within 1% | within 10% |\n"
                 "|---|---|---|---|---|\n";
      for (const SpectrumRecord& record : records)
        for (const std::string& group : branch_groups(record.spectrum))
        {
          unsigned int count = 0, within_1 = 0, within_10 = 0;
          for (const SpectrumMode& mode : record.spectrum.modes)
            if (!mode.spurious && mode.branch.substr(0, 1) == group)
            {
              ++count;
              within_1 += std::abs(mode.omega_ratio - 1.0) <= 0.01;
              within_10 += std::abs(mode.omega_ratio - 1.0) <= 0.1;
            }
          summary << "| " << record.label << " | " << group << " | " << count << " | "
                  << std::setprecision(3) << 100.0 * within_1 / count << "% | "
                  << 100.0 * within_10 / count << "% |\n";
        }
    }
    if (!time_step_ratios.empty())
    {
      summary << "\nRatios of dt_crit, as 'Time step ratios' asks:\n\n| configurations | dt_crit "
                 "ratio |\n|---|---|\n";
      const auto dt_crit = [&](const std::string& label) {
        for (const SpectrumRecord& record : records)
          if (record.label == label)
            return record.figures.critical_time_step();
        return std::numeric_limits<double>::quiet_NaN();
      };
      for (const auto& [a, b] : time_step_ratios)
        summary << "| dt_crit(" << a << ") / dt_crit(" << b << ") | " << std::setprecision(4)
                << dt_crit(a) / dt_crit(b) << " |\n";
    }
    for (const auto& note : notes)
      summary << "\n" << note << ".\n";
    if (!records.empty() && !records.front().mode_shape_files.empty())
      summary << "\nThe first " << n_mode_shapes
              << " mode shapes of every configuration: modes-<label>.vtu (ParaView) and the "
                 "contact sheets below.\n";

    output.files.insert(output.files.begin(), {{"spectrum.csv", table.str()},
                                               {"spectrum-summary.csv", figures_table.str()},
                                               {plot.file_name(), plot.str()}});
    if (reference)
    {
      CsvTable levels(
          {"method", "resolution", "N", "mode", "omega", "omega_extrapolated", "change"});
      for (const auto& level : reference->levels)
        for (std::size_t m = 0; m < level.wavenumbers.size(); ++m)
          levels.new_row()
              .add(reference->label)
              .add(level.resolution)
              .add(level.unknowns)
              .add(static_cast<unsigned int>(m + 1))
              .add(run.domain.wave_speed() * level.wavenumbers[m])
              .add(m < level.extrapolated.size() ? run.domain.wave_speed() * level.extrapolated[m]
                                                 : std::numeric_limits<double>::quiet_NaN())
              .add(level.change);
      output.files.push_back({"spectrum-reference.csv", levels.str()});
      CsvTable matches({"method", "reference_mode", "n", "omega_ratio", "mac"});
      bool any_match = false;
      for (const SpectrumRecord& record : records)
        for (const ReferenceMatch& match : record.reference_matches)
          matches.new_row()
              .add(record.label)
              .add(match.reference_mode)
              .add(match.n)
              .add(match.omega_ratio)
              .add(match.mac);
      for (const SpectrumRecord& record : records)
        any_match = any_match || !record.reference_matches.empty();
      if (any_match)
        output.files.push_back({"spectrum-reference-matches.csv", matches.str()});
    }
    output.plots.insert(output.plots.begin(), plot.name());
    output.summary = summary.str();
    return output;
  }

  /// Each reference mode's match by shape in every configuration, in the summary.
  std::string reference_matches_section(const std::vector<SpectrumRecord>& records) const
  {
    std::size_t n_modes = 0;
    for (const SpectrumRecord& record : records)
      n_modes = std::max(n_modes, record.reference_matches.size());
    if (n_modes == 0)
      return {};
    std::ostringstream text;
    text << "Each mode of the reference found by its shape among every configuration's modes: "
            "the computed mode of largest MAC with the reference's, sampled at the "
            "configuration's unknowns (the value of the nearest reference node), as omega_h / "
            "omega (its number in the sorted ordering, MAC). Where a configuration has modes "
            "the reference does not (a particle form's short waves), the numbers differ and "
            "the sorted comparison above pairs unlike modes. Data: "
            "[spectrum-reference-matches.csv](spectrum-reference-matches.csv).\n\n| method |";
    for (std::size_t m = 1; m <= n_modes; ++m)
      text << " mode " << m << " |";
    text << "\n|---|";
    for (std::size_t m = 0; m < n_modes; ++m)
      text << "---|";
    text << "\n";
    for (const SpectrumRecord& record : records)
    {
      if (record.reference_matches.empty())
        continue;
      text << "| " << record.label << " |";
      for (const ReferenceMatch& match : record.reference_matches)
        text << " " << std::fixed << std::setprecision(4) << match.omega_ratio << " (" << match.n
             << ", " << std::setprecision(2) << match.mac << ") |" << std::defaultfloat;
      text << "\n";
    }
    text << "\n";
    return text.str();
  }

  /// The reference's table in the summary.
  std::string reference_section(const RunDescription<dim>& run,
                                const ReferenceRecord& reference) const
  {
    const double c = run.domain.wave_speed();
    std::ostringstream text;
    const auto shown = [](const double value, const int digits) {
      std::ostringstream number;
      number << std::setprecision(digits) << value;
      return std::isfinite(value) ? number.str() : std::string("-");
    };
    text << "No closed form is known for this domain: every configuration is compared with '"
         << reference.label << "' refined, its resolution doubled, and its lowest "
         << reference_modes
         << " frequencies extrapolated (Richardson, each with the ratio of its last two "
            "differences, whose log2 is its observed rate) until the extrapolated ones change by "
            "less than "
         << reference_tolerance << " between two resolutions"
         << (reference.converged ? "" : " (not reached: the last change is in the table)")
         << "; the sorted ordering. Data: [spectrum-reference.csv](spectrum-reference.csv).\n\n"
         << "| resolution | unknowns | omega_1 (rad/s) | extrapolated omega_1 | rate of omega_1 | "
            "T_1 = 2 pi / omega_1 | extrapolated omega_"
         << reference_modes << " | largest change |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& level : reference.levels)
    {
      const bool extrapolated = !level.extrapolated.empty();
      const double omega_1 =
          c * (extrapolated ? level.extrapolated.front() : level.wavenumbers.front());
      text << "| " << level.resolution << " | " << level.unknowns << " | "
           << shown(c * level.wavenumbers.front(), 10) << " | "
           << (extrapolated ? shown(omega_1, 10) : "-") << " | " << shown(level.rate, 3) << " | "
           << shown(2 * dealii::numbers::PI / omega_1, 10) << " | "
           << (extrapolated ? shown(c * level.extrapolated.back(), 10) : "-") << " | "
           << shown(level.change, 3) << " |\n";
    }
    return text.str() + "\n";
  }

  /// The estimates of omega_1 beside the reference or exact one.
  std::string estimates_section(const RunDescription<dim>& run,
                                const ExactSpectrum<dim>& exact) const
  {
    const double omega_1 = run.domain.wave_speed() * exact.wavenumber(1);
    std::ostringstream text;
    text << "Estimates of omega_1 beside the " << (reference_label.empty() ? "exact" : "reference")
         << " " << std::setprecision(10) << omega_1
         << " rad/s:\n\n| estimate | omega_1 (rad/s) | T_1 = 2 pi / omega_1 | over the "
         << (reference_label.empty() ? "exact" : "reference") << " |\n|---|---|---|---|\n";
    for (const auto& [name, expression] : estimates)
    {
      const double omega = parse_expression(expression, run.domain, "Frequency estimates/" + name)
                               ->value(run.domain.sample_points().front());
      text << "| " << name << " | " << std::setprecision(10) << omega << " | "
           << 2 * dealii::numbers::PI / omega << " | " << std::setprecision(6) << omega / omega_1
           << " |\n";
    }
    return text.str() + "\n";
  }

  bool matched = false;
  std::string reference_label;
  /// The label of 'Methods' the verdict judges against; empty: no verdict.
  std::string baseline_label;
  unsigned int reference_modes = 6;
  double reference_tolerance = 1e-6;
  unsigned int reference_unknowns = 2000000;
  /// Pairs (name, expression) of estimates of omega_1.
  std::vector<std::pair<std::string, std::string>> estimates;
  ModeMatching matching;
  EigenSolver solver = EigenSolver::automatic;
  HighestEigenvalueMethod highest_method = HighestEigenvalueMethod::automatic;
  unsigned int n_wanted = 20;
  double target_frequency = 0.0;
  unsigned int n_mode_shapes = 0;
  /// Pairs (a, b) of labels for dt_crit(a) / dt_crit(b).
  std::vector<std::pair<std::string, std::string>> time_step_ratios;
};
} // namespace

SPHFEM_REGISTER_STUDY(SpectrumStudy,
                      "spectrum",
                      "omega_h/omega for every mode of every method, in spectrum.csv, with "
                      "dt_crit and the accurate fractions in spectrum-summary.csv")
} // namespace sphfem

#include "transient_load.h"
#include "transient_rendering.h"
#include "transient_stations.h"

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/number_text.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/solvers/time_integrator.h>
#include <sphfem/studies/parallel_tasks.h>
#include <sphfem/studies/transient_run.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

const SelectionTable<TimeScheme>& scheme_names()
{
  static const SelectionTable<TimeScheme> names{
      {"central-difference", TimeScheme::central_difference},
      {"average-acceleration", TimeScheme::average_acceleration}};
  return names;
}

/// The distance between neighbouring unknowns along x: the span of their distinct x over the
/// number of gaps (dx for a lattice, whichever boundary particles are unknowns; h / p for
/// FE_Q(p) on a uniform mesh).
template <int dim>
double spacing_along_x(const std::vector<dealii::Point<dim>>& coordinates, const double length)
{
  std::vector<double> x;
  for (const auto& point : coordinates)
    x.push_back(point[0]);
  std::sort(x.begin(), x.end());
  const auto distinct = std::unique(x.begin(), x.end(), [&](const double a, const double b) {
    return std::abs(a - b) < 1e-9 * length;
  });
  const std::ptrdiff_t count = distinct - x.begin();
  return count > 1 ? (x[count - 1] - x[0]) / (count - 1) : length;
}

/// The `transient` study: B u'' + A u = f(t) of every method configuration integrated in time
/// (formulas section 10) under a step end stress, an impact on a rigid wall, a discrete mode or
/// initial values given as expressions, against the exact solution at stations.
template <int dim>
class TransientStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Time integration", "central-difference",
                  dealii::Patterns::List(scheme_names().pattern(), 1),
                  "Comma-separated schemes, each run for every configuration: central-difference "
                  "(explicit, stable up to dt_crit = 2 / omega_max) and average-acceleration "
                  "(Newmark, beta = 1/4, gamma = 1/2: implicit, unconditionally stable).");
    declare_entry(prm, "Time step", "0.5", dealii::Patterns::List(PositiveDouble(), 1),
                  "Comma-separated time steps, each run for every configuration and scheme: a "
                  "fraction of each configuration's own dt_crit (computed from "
                  "its operator, as the spectrum study does), or with 'Time step unit' = absolute "
                  "a time in units of L / c.");
    declare_entry(prm, "Time step unit", "critical",
                  dealii::Patterns::Selection("critical|absolute"),
                  "critical: 'Time step' is a fraction of dt_crit; absolute: a time in L / c.");
    declare_entry(prm, "End time", "8", dealii::Patterns::Double(),
                  "Length of the run in units of L / c (positive): 4 is one period of the "
                  "step-loaded bar.");
    TransientLoad<dim>::declare_parameters(prm);
    declare_entry(prm, "Station component", "x", dealii::Patterns::Selection("x|y|z"),
                  "Elasticity: the component of the displacement (and of the velocity) the "
                  "stations record, such as y for the tip of a cantilever; the strain is always "
                  "du_x / dx. Not used for the scalar wave.");
    declare_entry(prm, "Compare with the lowest mode", "false", dealii::Patterns::Bool(),
                  "With 'Load' = initial-value: also compute each configuration's own lowest "
                  "deformation mode (ARPACK, as the spectrum study does) and report 2 pi / "
                  "omega_1 beside the period of u measured at the first station (from its zero "
                  "crossings).");
    declare_entry(prm, "Stations", "", dealii::Patterns::Anything(),
                  "Points where u, v and the stress are recorded, separated by ';', each with "
                  "its coordinates separated by spaces (in 1D a position on the bar); the "
                  "nearest unknown (for u and v; the field at the station itself for a method "
                  "whose unknowns are not point values, such as splines) and the nearest point "
                  "where the method gives the strain (for the stress) are taken. Empty: the "
                  "centres of the faces x = L and x = 0.");
    declare_entry(prm, "Allow unstable", "false", dealii::Patterns::Bool(),
                  "Run central differences above dt_crit (the run then grows without bound and is "
                  "reported unstable) instead of refusing the time step.");
    declare_entry(prm, "Rows per station", "400", dealii::Patterns::Integer(2),
                  "At least how many instants of each run transient.csv keeps per station "
                  "(evenly spaced in steps, the last one included).");
    declare_entry(prm, "Field rows", "200", dealii::Patterns::Integer(0),
                  "In 1D: how many instants of each run transient-field.csv keeps of the stress "
                  "along the whole bar (the x-t diagram transient-xt); 0: none.");
    declare_entry(prm, "Output times", "", dealii::Patterns::List(dealii::Patterns::Double(), 0),
                  "Comma-separated times (in L / c) at which the displacement of every run is "
                  "written as VTU (transient-<run>-<k>.vtu, with the series transient-<run>.pvd "
                  "for ParaView) and drawn (transient-snapshots-<run>); empty: none.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    schemes.clear();
    for (const auto& name : dealii::Utilities::split_string_list(prm.get("Time integration")))
      schemes.push_back(scheme_names().value(name));
    time_steps.clear();
    for (const auto& value : dealii::Utilities::split_string_list(prm.get("Time step")))
      time_steps.push_back(dealii::Utilities::string_to_double(value));
    absolute_time_step = prm.get("Time step unit") == "absolute";
    end_time = prm.get_double("End time");
    load.parse_parameters(prm);
    station_text = prm.get("Stations");
    station_component = std::string("xyz").find(prm.get("Station component"));
    compare_with_lowest_mode = prm.get_bool("Compare with the lowest mode");
    allow_unstable = prm.get_bool("Allow unstable");
    rows_per_station = prm.get_integer("Rows per station");
    field_rows = prm.get_integer("Field rows");
    output_times.clear();
    for (const auto& value : dealii::Utilities::split_string_list(prm.get("Output times")))
      output_times.push_back(dealii::Utilities::string_to_double(value));
  }

  void check(const RunDescription<dim>& run) const override
  {
    if (!(end_time > 0.0))
      throw InputError("entry 'End time' = " + printed(end_time) +
                       ": the run must last a positive time (in units of L / c)");
    const Domain<dim>& domain = run.domain;
    load.check(domain);
    const bool vector = domain.n_components() > 1;
    if (station_component >= domain.n_components() && vector)
      throw InputError("entry 'Station component' = " + std::string(1, "xyz"[station_component]) +
                       ": the displacement has " + std::to_string(domain.n_components()) +
                       " components");
    for (const double time_step : time_steps)
      if (!absolute_time_step && time_step > 1.0 && !allow_unstable &&
          std::count(schemes.begin(), schemes.end(), TimeScheme::central_difference) > 0)
        throw InputError("entry 'Time step' = " + printed(time_step) +
                         " of dt_crit: central differences are unstable above dt_crit; set "
                         "'Allow unstable' = true to run it anyway");
    for (const double time : output_times)
      if (!(time >= 0.0 && time <= end_time))
        throw InputError("entry 'Output times': " + printed(time) +
                         " is not within the run, from 0 to 'End time' = " + printed(end_time));
    parse_stations(station_text, domain);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override;

private:
  /// What every run of one configuration's `problem` shares; see TransientLoad::apply.
  TransientSetup<dim> setup_of(const DiscreteProblem<dim>& problem,
                               const Domain<dim>& domain,
                               const std::vector<dealii::Point<dim>>& points,
                               double& omega_h) const;

  /// Every scheme with every time step.
  std::vector<std::pair<TimeScheme, double>> variants() const
  {
    std::vector<std::pair<TimeScheme, double>> result;
    for (const TimeScheme scheme : schemes)
      for (const double time_step : time_steps)
        result.emplace_back(scheme, time_step);
    return result;
  }

  std::vector<TimeScheme> schemes;
  std::vector<double> time_steps;
  bool absolute_time_step = false;
  double end_time = 8.0;
  TransientLoad<dim> load;
  std::string station_text;
  /// The displacement's component the stations record.
  unsigned int station_component = 0;
  bool compare_with_lowest_mode = false;
  bool allow_unstable = false;
  unsigned int rows_per_station = 400;
  unsigned int field_rows = 200;
  std::vector<double> output_times;
};

template <int dim>
TransientSetup<dim> TransientStudy<dim>::setup_of(const DiscreteProblem<dim>& problem,
                                                  const Domain<dim>& domain,
                                                  const std::vector<dealii::Point<dim>>& points,
                                                  double& omega_h) const
{
  const unsigned int n = problem.size();
  TransientSetup<dim> setup;
  setup.problem = &problem;
  setup.u0.reinit(n);
  setup.v0.reinit(n);
  setup.end_time = end_time;
  setup.rows_per_station = rows_per_station;
  setup.field_rows = dim == 1 ? field_rows : 0;
  setup.output_times = output_times;
  std::sort(setup.output_times.begin(), setup.output_times.end());
  setup.spacing = spacing_along_x(problem.coordinates, domain.edge_lengths[0]);
  // A displacement's stations record one of its components.
  const unsigned int component = problem.n_components > 1 ? station_component : 0;
  place_stations(problem, points, component, setup);
  load.apply(problem, domain, component,
             load.kind() == LoadKind::initial_value && compare_with_lowest_mode, setup, omega_h);
  return setup;
}

template <int dim>
StudyOutput TransientStudy<dim>::run(const RunDescription<dim>& run, RunLog& log) const
{
  const Domain<dim>& domain = run.domain;
  const double length = domain.edge_lengths[0];
  const std::vector<dealii::Point<dim>> points = parse_stations(station_text, domain);
  CsvTable history({"run", "method", "scheme", "t", "station", "x", "u", "v", "u_exact", "v_exact",
                    "x_stress", "stress", "stress_exact"});
  CsvTable summary_table({"run",
                          "method",
                          "scheme",
                          "N",
                          "dt",
                          "dt_crit",
                          "steps",
                          "u_error_max",
                          "u_error_l2",
                          "v_error_max",
                          "v_error_l2",
                          "stress_error_max",
                          "stress_error_l2",
                          "stress_overshoot",
                          "front_width",
                          "energy_drift",
                          "stable",
                          "omega_h",
                          "period_predicted",
                          "period_measured",
                          "period_lowest_mode"});
  // transient-field.csv: a block per run (gnuplot's index), a scan per instant; t, x and the
  // stress first, where the columns a sweep adds after `method` do not move them.
  std::ostringstream field_table;
  field_table << "t,x,stress,run,method,scheme\n";
  std::vector<std::string> field_titles;
  std::vector<ResultFile> snapshot_files;
  std::vector<std::string> snapshot_plots;
  std::vector<std::string> period_notes;

  const TransientPlotUnits units = load.plot_units(length);
  std::ostringstream summary;
  summary << "## Transient, " << load.description() << "\n\n"
          << "Integrated until t = " << end_time
          << " L / c. Errors at the stations of u, v and the stress (sigma / E, from each "
             "method's own gradient: a particle's gradient row, an element's derivative at its "
             "cell's centre) against "
          << load.reference_description()
          << ", relative to their largest exact values; the overshoot is max |sigma| / max "
             "|sigma_exact| - 1 at the station nearest x = 0 (the fixed end), the front "
             "width the rise of the stress from 10% to 90% at t = L / 2 in spacings of the "
             "unknowns along x. The energy drift is the largest change of 1/2 v^T B v + 1/2 u^T "
             "A u - f^T u over its scale, for symmetric operators (a collocation operator "
             "conserves no such energy); a run whose energy leaves that scale a thousandfold is "
             "stopped and reported unstable. Data: [transient.csv](transient.csv), "
             "[transient-summary.csv](transient-summary.csv).\n\n"
          << "| method | scheme | N | dt / dt_crit | steps | u error (max) | u error (L2) | "
             "stress error (L2) | overshoot | front width | energy drift | stable |\n"
             "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  // The stress at the station nearest x = 0 (the fixed end with the default stations).
  TransientHistoryPlots history_plots(
      units, load.description(), end_time, nearest_to_the_fixed_end(points) + 1,
      load.has_exact_solution(), load.kind() != LoadKind::initial_value);
  // Each configuration's runs are computed on its own (side by side where the plan says so)
  // and rendered in the order of the configurations as soon as they and those before are done,
  // so that one after another only one configuration's problem is held at a time.
  struct ConfigurationRuns
  {
    DiscreteProblem<dim> problem;
    TransientSetup<dim> setup;
    double dt_crit = std::nan("");
    double omega_h = std::nan("");
    double period_lowest_mode = std::nan("");
    bool released = true;
    /// By variant.
    std::vector<double> dt;
    std::vector<TransientResult> results;
    std::vector<std::string> lines;
  };
  const std::vector<std::pair<TimeScheme, double>> all_variants = variants();
  const unsigned int n_rigid = domain.exact_spectrum().n_rigid_modes();
  const ParallelPlan plan =
      announced_plan(run, log, "transient", run.methods.size() * all_variants.size());
  std::vector<std::unique_ptr<ConfigurationRuns>> runs(run.methods.size());
  const auto compute = [&](const unsigned int c) {
    const auto& configuration = run.methods[c];
    auto record = std::make_unique<ConfigurationRuns>();
    record->problem = for_configuration(run, configuration, [&] {
      const auto timing = log.stage("transient/" + configuration.label + "/operator");
      return configuration.method->eigenproblem(domain, configuration.method->resolution(domain),
                                                true);
    });
    const DiscreteProblem<dim>& problem = record->problem;
    for_configuration(run, configuration, [&] {
      if (problem.distributed)
        throw InputError("the transient study runs in one process; run it without mpirun");
      if (load.kind() == LoadKind::step_stress &&
          (problem.boundary_load.size() < 2 || problem.boundary_load[1].size() == 0))
        throw InputError("its method gives no load of an end stress on the face x = L");
    });
    const HighestEigenvalue highest = [&] {
      const auto timing = log.stage("transient/" + configuration.label + "/dt_crit");
      return highest_eigenvalue(problem);
    }();
    record->dt_crit = 2.0 / std::sqrt(std::abs(highest.value));
    // The configuration's own lowest deformation mode, when asked for: its period 2 pi /
    // omega_1 beside the one measured.
    if (load.kind() == LoadKind::initial_value && compare_with_lowest_mode)
    {
      const auto timing = log.stage("transient/" + configuration.label + "/lowest mode");
      const double k = dealii::numbers::PI / domain.characteristic_length();
      const Eigenpairs lowest = for_configuration(run, configuration, [&] {
        return arpack_eigenpairs(problem, std::min(n_rigid + 4, problem.size() - 3), -0.5 * k * k);
      });
      if (lowest.values.size() > n_rigid && lowest.values[n_rigid].real() > 0.0)
        record->period_lowest_mode = 2.0 * pi / std::sqrt(lowest.values[n_rigid].real());
    }
    record->setup = for_configuration(
        run, configuration, [&] { return setup_of(problem, domain, points, record->omega_h); });
    record->released = load.kind() != LoadKind::mode || std::isfinite(record->omega_h);

    for (const auto& [scheme, time_step] : all_variants)
    {
      const std::string scheme_name = scheme_names().name(scheme);
      const double dt = absolute_time_step ? time_step : time_step * record->dt_crit;
      if (scheme == TimeScheme::central_difference && dt > record->dt_crit && !allow_unstable)
        for_configuration(run, configuration, [&] {
          throw InputError("'Time step' = " + printed(dt) +
                           " L / c is above its dt_crit = " + printed(record->dt_crit) +
                           " for central differences; set 'Allow unstable' = true to run it "
                           "anyway");
        });
      TransientResult result;
      if (record->released)
      {
        const auto timing = log.stage("transient/" + configuration.label + "/" + scheme_name);
        result = integrate(record->setup, scheme, dt);
      }
      else
      {
        result.stable = false;
        result.rows.resize(points.size());
      }
      std::ostringstream line;
      line << configuration.label << ", " << scheme_name << ": " << result.steps << " steps of "
           << dt / record->dt_crit << " dt_crit, "
           << (!record->released                ? "not run"
               : !result.stable                 ? "unstable"
               : std::isnan(result.u_error_max) ? "no exact solution"
                                                : "max error " + printed(result.u_error_max));
      // One after another, each run is reported as it ends; side by side, in order.
      if (plan.threads == 1)
        log.step_done(line.str());
      else
        record->lines.push_back(line.str());
      record->dt.push_back(dt);
      record->results.push_back(std::move(result));
    }
    runs[c] = std::move(record);
  };

  unsigned int run_number = 0;
  const auto render = [&](const unsigned int c) {
    const auto& configuration = run.methods[c];
    const ConfigurationRuns& record = *runs[c];
    const DiscreteProblem<dim>& problem = record.problem;
    const double dt_crit = record.dt_crit;
    const double omega_h = record.omega_h;
    const double period_lowest_mode = record.period_lowest_mode;
    const bool released = record.released;
    for (const std::string& line : record.lines)
      log.step_done(line);
    for (std::size_t variant = 0; variant < all_variants.size(); ++variant)
    {
      const TimeScheme scheme = all_variants[variant].first;
      const std::string scheme_name = scheme_names().name(scheme);
      ++run_number;
      const double dt = record.dt[variant];
      const TransientResult& result = record.results[variant];
      // The phase per step of a mode omega_h, and the period it makes.
      const double theta = scheme == TimeScheme::central_difference
                               ? 2.0 * std::asin(std::min(1.0, omega_h * dt / 2.0))
                               : 2.0 * std::atan(omega_h * dt / 2.0);
      // None for a mode not released, nor above central differences' limit omega_h dt = 2.
      const bool periodic = load.kind() == LoadKind::mode && std::isfinite(omega_h) &&
                            (scheme == TimeScheme::average_acceleration || omega_h * dt <= 2.0);
      const double period_predicted = periodic ? 2.0 * pi * dt / theta : std::nan("");
      const bool stable = result.stable;
      const double none = std::nan("");
      for (std::size_t s = 0; s < points.size(); ++s)
        for (const auto& row : result.rows[s])
          history.new_row()
              .add(run_number)
              .add(configuration.label)
              .add(scheme_name)
              .add(row.t)
              .add(static_cast<unsigned int>(s + 1))
              .add(row.x)
              .add(row.u)
              .add(row.v)
              .add(row.u_exact)
              .add(row.v_exact)
              .add(row.x_stress)
              .add(row.stress)
              .add(row.stress_exact);
      const std::string title =
          configuration.label + " (" + scheme_name +
          (time_steps.size() > 1 ? ", " + printed(dt / dt_crit) + " dt_crit" : "") + ")";
      if (dim == 1 && field_rows > 1)
      {
        // gnuplot counts a block only if it holds a line: a run not made gets one of NaN.
        if (result.field.empty())
          field_table << "nan,nan,nan," << run_number << ',' << configuration.label << ','
                      << scheme_name << '\n';
        for (const auto& [t, strain] : result.field)
        {
          for (unsigned int p = 0; p < strain.size(); ++p)
            field_table << csv_number(t) << ',' << csv_number(problem.strain_points[p][0]) << ','
                        << csv_number(strain[p]) << ',' << run_number << ',' << configuration.label
                        << ',' << scheme_name << '\n';
          field_table << '\n';
        }
        field_table << "\n\n";
        field_titles.push_back(title + (!released ? ", not run"
                                        : stable  ? ""
                                                  : ", stopped: unstable"));
      }
      if (!result.snapshots.empty() && problem.field_output)
        snapshot_plots.push_back(render_snapshots(problem, result.snapshots, record.setup.u_scale,
                                                  run_number, configuration.label, title, stable,
                                                  snapshot_files));

      summary_table.new_row()
          .add(run_number)
          .add(configuration.label)
          .add(scheme_name)
          .add(problem.size())
          .add(dt)
          .add(dt_crit)
          .add(result.steps)
          .add(stable ? result.u_error_max : none)
          .add(stable ? result.u_error_l2 : none)
          .add(stable ? result.v_error_max : none)
          .add(stable ? result.v_error_l2 : none)
          .add(stable ? result.stress_error_max : none)
          .add(stable ? result.stress_error_l2 : none)
          .add(stable ? result.stress_overshoot : none)
          .add(stable ? result.front_width : none)
          .add(stable && problem.symmetric ? result.energy_drift : none)
          .add(stable ? 1u : 0u)
          .add(omega_h)
          .add(period_predicted)
          .add(stable ? result.period_measured : none)
          .add(period_lowest_mode);
      if (std::isfinite(period_lowest_mode))
        period_notes.push_back(
            configuration.label + ", " + scheme_name + ": " +
            (stable ? "the period of u at station 1 is " + printed(result.period_measured) +
                          ", 2 pi / omega_1 of its lowest mode " + printed(period_lowest_mode) +
                          " (relative difference " +
                          printed(result.period_measured / period_lowest_mode - 1.0) + ")"
                    : "the run grew without bound, so no period is measured against 2 pi / "
                      "omega_1 of its lowest mode, " +
                          printed(period_lowest_mode)));
      const auto shown = [&](const double value) {
        return stable && std::isfinite(value) ? printed(value) : std::string("-");
      };
      summary << "| " << configuration.label << " | " << scheme_name << " | " << problem.size()
              << " | " << dt / dt_crit << " | " << result.steps << " | "
              << shown(result.u_error_max) << " | " << shown(result.u_error_l2) << " | "
              << shown(result.stress_error_l2) << " | " << shown(result.stress_overshoot) << " | "
              << shown(result.front_width) << " | "
              << (problem.symmetric ? shown(result.energy_drift) : "-") << " | "
              << (!released ? "not run: the mode's eigenvalue is not real and positive"
                  : stable  ? "yes"
                            : "no: grew without bound, stopped at t = " + printed(result.end_time))
              << " |\n";

      history_plots.add_run(run_number, title);
    }
    runs[c].reset();
  };
  run_tasks(run.methods.size(), plan, compute, render);
  StudyOutput output;
  output.files = {{"transient.csv", history.str()}, {"transient-summary.csv", summary_table.str()}};
  for (const GnuplotScript* plot : {&history_plots.end(), &history_plots.stress()})
  {
    output.files.push_back({plot->file_name(), plot->str()});
    output.plots.push_back(plot->name());
  }
  if (!field_titles.empty())
  {
    output.files.push_back({"transient-field.csv", field_table.str()});
    output.files.push_back(
        {"transient-xt.gp", xt_script(field_titles, units.stress, units.stress_name,
                                      load.plane_wave(), length, end_time)});
    output.plots.push_back("transient-xt");
  }
  for (auto& file : snapshot_files)
    output.files.push_back(std::move(file));
  for (const auto& name : snapshot_plots)
    output.plots.push_back(name);
  for (const auto& note : period_notes)
    summary << "\n" << note << ".\n";
  output.summary = summary.str();
  return output;
}
} // namespace

SPHFEM_REGISTER_STUDY(TransientStudy,
                      "transient",
                      "B u'' + A u = f(t) integrated in time by central differences or Newmark's "
                      "average acceleration, under a step end stress, an impact on a rigid wall, "
                      "a discrete mode or initial values; transient.csv, transient-summary.csv "
                      "and plots of the end displacement, the fixed-end stress and the x-t "
                      "diagram of the stress")
} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/field_output.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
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
#include <sphfem/solvers/time_integrator.h>
#include <sphfem/studies/mode_shape_output.h>
#include <sphfem/studies/plane_wave.h>
#include <sphfem/studies/transient_run.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/function.h>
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

/// A number as the terminal and the summary print it: six significant digits.
std::string general(const double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}

enum class LoadKind
{
  step_stress,
  impact,
  mode,
  initial_value
};

const SelectionTable<LoadKind>& load_names()
{
  static const SelectionTable<LoadKind> names{{"step-stress", LoadKind::step_stress},
                                              {"impact", LoadKind::impact},
                                              {"mode", LoadKind::mode},
                                              {"initial-value", LoadKind::initial_value}};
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

/// The index of the station with the smallest x.
template <int dim>
unsigned int nearest_to_the_fixed_end(const std::vector<dealii::Point<dim>>& points)
{
  return std::min_element(points.begin(), points.end(),
                          [](const auto& a, const auto& b) { return a[0] < b[0]; }) -
         points.begin();
}

/// The x-t diagrams of transient-field.csv, one pm3d map per run (block `index` k - 1 for run
/// k): the stress over `unit` (named `unit_name`), on a diverging palette, from -2.5 to 2.5
/// units if `fixed_range`.
std::string xt_script(const std::vector<std::string>& titles,
                      const double unit,
                      const std::string& unit_name,
                      const bool fixed_range,
                      const double length,
                      const double end_time)
{
  const std::size_t n_panels = titles.size();
  const std::size_t n_columns = std::min<std::size_t>(4, n_panels);
  const std::size_t n_rows = (n_panels + n_columns - 1) / n_columns;
  const std::string size =
      std::to_string(n_columns * 330) + "," + std::to_string(n_rows * 330 + 40);
  std::ostringstream out;
  out << "# Written by sphfem; restyle freely, then run: gnuplot transient-xt.gp\n"
      << "set datafile separator comma\n"
      << "set view map\nset pm3d map\n"
      << "set palette defined (-1 \"#2166ac\", 0 \"#f7f7f7\", 1 \"#b2182b\")\n"
      << (fixed_range ? "set cbrange [-2.5:2.5]\n" : "")
      << "set xlabel \"x\"\nset ylabel \"t (c = 1)\"\n"
      << "set xrange [0:" << length << "]\nset yrange [0:" << end_time << "]\nunset key\n";
  const auto draw = [&](const std::string& terminal, const std::string& extension) {
    out << "\n"
        << terminal << "\nset output 'transient-xt." << extension << "'\n"
        << "set multiplot layout " << n_rows << "," << n_columns << " title \"Stress sigma / "
        << unit_name << " against x and t\" noenhanced\n";
    for (std::size_t k = 0; k < n_panels; ++k)
      out << "set title \"" << titles[k] << "\" noenhanced\n"
          << "splot 'transient-field.csv' index " << k << " using 5:4:($6 / " << unit
          << ") with pm3d\n";
    out << "unset multiplot\n";
  };
  draw("set terminal svg size " + size + " dynamic noenhanced font \"sans,10\"", "svg");
  draw("set terminal pngcairo size " + size + " noenhanced font \"sans,9\"", "png");
  return out.str();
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
    declare_entry(prm, "Load", "step-stress", load_names().pattern(),
                  "step-stress: the end x = L pulled with sigma_0 = E g from t = 0 (see 'End "
                  "strain'); impact: the body moving with the velocity -v0 (see 'Impact "
                  "velocity') strikes a rigid wall at x = 0 at t = 0, the contact lasting until "
                  "t = 2 L / c (later the body is held at the wall); both on a body fixed at x = "
                  "0 and free elsewhere (elasticity: the roller strip, fixed or on a roller at x "
                  "= 0, on rollers at the faces normal to y and z, free at x = L, which carries a "
                  "P wave at c_P), against d'Alembert's solution. mode: the "
                  "configuration's own discrete mode 'Mode' (by increasing omega_h, largest "
                  "value 1) released from rest, against cos(omega_h t) times it, with the period "
                  "each scheme predicts and the one measured. initial-value: 'Initial "
                  "displacement' and 'Initial velocity' at the unknowns, against 'Exact "
                  "displacement' if given.");
    declare_entry(prm, "Mode", "1", dealii::Patterns::Integer(1),
                  "With 'Load' = mode: which discrete mode (at most 2500 unknowns: the "
                  "eigenvectors are dense LAPACK's).");
    declare_entry(prm, "End strain", "0.01", PositiveDouble(),
                  "With 'Load' = step-stress: g = sigma_0 / E (sigma_0 / T on a membrane, sigma_0 "
                  "/ (lambda + 2 mu) on an elastic roller strip: the strain behind the P wave's "
                  "front): the end x = L is pulled with the stress sigma_0 from t = 0.");
    declare_entry(prm, "Impact velocity", "0.01", PositiveDouble(),
                  "With 'Load' = impact: v0 / c, the speed of the body towards the wall; the "
                  "stress at the wall is -E v0 / c.");
    declare_entry(prm, "Initial displacement", "0", dealii::Patterns::Anything(),
                  "With 'Load' = initial-value: u at t = 0, an expression in x (x, y, z in 2D "
                  "and 3D) with the constants pi and L, taken at the unknowns (splines: "
                  "interpolated at the points their coefficients are attached to); for "
                  "elasticity one expression per component, separated by ';'.");
    declare_entry(prm, "Initial velocity", "0", dealii::Patterns::Anything(),
                  "With 'Load' = initial-value: du/dt at t = 0, as 'Initial displacement'.");
    declare_entry(prm, "Exact displacement", "", dealii::Patterns::Anything(),
                  "With 'Load' = initial-value: the exact u, an expression in x (x, y, z) and t "
                  "(in units of L / c, with c = 1; for elasticity one per component), against "
                  "which the errors are measured; empty: none.");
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
    load = load_names().value(prm.get("Load"));
    mode = prm.get_integer("Mode");
    end_strain = prm.get_double("End strain");
    impact_velocity = prm.get_double("Impact velocity");
    initial_displacement = prm.get("Initial displacement");
    initial_velocity = prm.get("Initial velocity");
    exact_displacement = prm.get("Exact displacement");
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
      throw InputError("entry 'End time' = " + general(end_time) +
                       ": the run must last a positive time (in units of L / c)");
    const Domain<dim>& domain = run.domain;
    // A plane wave along x: a scalar field fixed at x = 0 and free elsewhere; a displacement
    // fixed or on a roller at x = 0, on rollers across (no lateral strain) and free at x = L.
    const bool vector = domain.n_components() > 1;
    bool pulled_bar = domain.shape == Shape::box &&
                      (domain.condition(0) == BoundaryCondition::fixed ||
                       (vector && domain.condition(0) == BoundaryCondition::roller)) &&
                      domain.condition(1) == BoundaryCondition::free;
    for (unsigned int part = 2; part < 2 * dim; ++part)
      pulled_bar = pulled_bar && domain.condition(part) ==
                                     (vector ? BoundaryCondition::roller : BoundaryCondition::free);
    if (plane_wave() && !pulled_bar)
      throw InputError("entry 'Load' = " + load_names().name(load) +
                       (vector ? ": it needs the roller strip, a box fixed or on a roller at x = "
                                 "0, on rollers at the faces normal to y and z and free at x = L"
                               : ": it needs a box fixed at x = 0 and free elsewhere") +
                       " (the domain is " + domain.description() + ")");
    if (station_component >= domain.n_components() && vector)
      throw InputError("entry 'Station component' = " + std::string(1, "xyz"[station_component]) +
                       ": the displacement has " + std::to_string(domain.n_components()) +
                       " components");
    for (const double time_step : time_steps)
      if (!absolute_time_step && time_step > 1.0 && !allow_unstable &&
          std::count(schemes.begin(), schemes.end(), TimeScheme::central_difference) > 0)
        throw InputError("entry 'Time step' = " + general(time_step) +
                         " of dt_crit: central differences are unstable above dt_crit; set "
                         "'Allow unstable' = true to run it anyway");
    for (const double time : output_times)
      if (!(time >= 0.0 && time <= end_time))
        throw InputError("entry 'Output times': " + general(time) +
                         " is not within the run, from 0 to 'End time' = " + general(end_time));
    if (load == LoadKind::initial_value)
      expressions(domain);
    stations(domain);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override;

private:
  /// What every run of one configuration's `problem` shares. With 'Load' = mode, `omega_h`
  /// receives the mode's omega_h, NaN if its eigenvalue is not real and positive (then there
  /// is no standing wave to release); throws InputError for a mode out of reach.
  TransientSetup<dim> setup_of(const DiscreteProblem<dim>& problem,
                               const Domain<dim>& domain,
                               const std::vector<dealii::Point<dim>>& points,
                               double& omega_h) const;

  /// The load in words, for titles.
  std::string load_description() const
  {
    switch (load)
    {
    case LoadKind::step_stress:
      return "step end stress sigma_0 = " + general(end_strain) + " E";
    case LoadKind::impact:
      return "impact on a rigid wall at v0 = " + general(impact_velocity) + " c";
    case LoadKind::mode:
      return "discrete mode " + std::to_string(mode) + " released from rest";
    case LoadKind::initial_value:
      break;
    }
    return "initial values";
  }

  /// A load whose exact solution is the plane wave of FixedFreeBar.
  bool plane_wave() const { return load == LoadKind::step_stress || load == LoadKind::impact; }

  /// The parsed initial values and exact solution of 'Load' = initial-value (the exact one
  /// null if not given); throws InputError naming the entry.
  struct Expressions
  {
    std::unique_ptr<dealii::Function<dim, double>> displacement, velocity, exact;
  };
  Expressions expressions(const Domain<dim>& domain) const
  {
    const unsigned int n = domain.n_components();
    Expressions parsed;
    parsed.displacement = parse_expression(initial_displacement, domain, "Initial displacement", n);
    parsed.velocity = parse_expression(initial_velocity, domain, "Initial velocity", n);
    if (!dealii::Utilities::trim(exact_displacement).empty())
      parsed.exact = parse_expression(exact_displacement, domain, "Exact displacement", n, true);
    return parsed;
  }

  /// The stations as points; throws InputError for one outside the domain or malformed.
  std::vector<dealii::Point<dim>> stations(const Domain<dim>& domain) const
  {
    std::vector<dealii::Point<dim>> points;
    if (dealii::Utilities::trim(station_text).empty())
    {
      dealii::Point<dim> end;
      end[0] = domain.edge_lengths[0];
      for (unsigned int k = 1; k < dim; ++k)
        end[k] = 0.5 * domain.edge_lengths[k];
      points.push_back(end);
      end[0] = 0.0;
      points.push_back(end);
      return points;
    }
    for (const auto& text : dealii::Utilities::split_string_list(station_text, ';'))
    {
      const auto coordinates = dealii::Utilities::split_string_list(text, ' ');
      std::vector<std::string> numbers;
      for (const auto& c : coordinates)
        if (!c.empty())
          numbers.push_back(c);
      dealii::Point<dim> point;
      bool valid = numbers.size() == dim;
      for (unsigned int k = 0; k < numbers.size() && valid; ++k)
        try
        {
          std::size_t used = 0;
          point[k] = std::stod(numbers[k], &used);
          valid = used == numbers[k].size();
        }
        catch (const std::exception&)
        {
          valid = false;
        }
      if (!valid)
        throw InputError("entry 'Stations': '" + text + "' is not a point of " +
                         std::to_string(dim) + " coordinates separated by spaces");
      if (!domain.contains(point))
        throw InputError("entry 'Stations': '" + text + "' lies outside the domain (" +
                         domain.description() + ")");
      points.push_back(point);
    }
    return points;
  }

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
  LoadKind load = LoadKind::step_stress;
  unsigned int mode = 1;
  double end_strain = 0.01;
  double impact_velocity = 0.01;
  std::string initial_displacement = "0";
  std::string initial_velocity = "0";
  std::string exact_displacement;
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
  const double length = domain.edge_lengths[0];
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
  setup.spacing = spacing_along_x(problem.coordinates, length);
  omega_h = std::nan("");

  // The field at each station: at the station itself where the method evaluates its field
  // anywhere, else the nearest unknown's value; and the nearest strain point.
  const auto nearest = [](const std::vector<dealii::Point<dim>>& candidates,
                          const dealii::Point<dim>& point) {
    unsigned int best = 0;
    for (unsigned int i = 0; i < candidates.size(); ++i)
      if (candidates[i].distance(point) < candidates[best].distance(point))
        best = i;
    return best;
  };
  setup.overshoot_station = nearest_to_the_fixed_end(points);
  // A displacement's stations record one of its components: the nearest unknown of it.
  const unsigned int component = problem.n_components > 1 ? station_component : 0;
  const auto nearest_of_component = [&](const dealii::Point<dim>& point) {
    unsigned int best = n;
    for (unsigned int i = 0; i < n; ++i)
      if (problem.component(i) == component &&
          (best == n ||
           problem.coordinates[i].distance(point) < problem.coordinates[best].distance(point)))
        best = i;
    return best;
  };
  for (const auto& point : points)
  {
    if (problem.field_at)
    {
      setup.station_weights.push_back(problem.field_at(point));
      setup.station_points.push_back(point);
    }
    else
    {
      const unsigned int i = problem.n_components > 1 ? nearest_of_component(point)
                                                      : nearest(problem.coordinates, point);
      if (i == n)
        throw InputError("entry 'Station component': no unknown holds that component (the "
                         "boundary holds it everywhere)");
      setup.station_weights.push_back({{i, 1.0}});
      setup.station_points.push_back(problem.coordinates[i]);
    }
    setup.station_strain_point.push_back(nearest(problem.strain_points, point));
  }
  const std::vector<dealii::Point<dim>>& at = setup.station_points;

  const double none = std::nan("");
  if (plane_wave())
  {
    const FixedFreeBar bar(length);
    const bool step = load == LoadKind::step_stress;
    const double g = end_strain, v0 = impact_velocity;
    // The plane wave travels at r = c_L / c (elasticity: the P wave's c_P / c_S); its strain
    // g needs the stress g r^2 (rho c^2 units: (lambda + 2 mu) / mu).
    const double r = domain.equation->longitudinal_speed_ratio();
    const auto exact = [bar, step, g, v0, r](const double x, const double t) {
      WaveState state = step ? bar.step_load(g, x, r * t) : bar.impact(v0, x, r * t);
      state.v *= r;
      return state;
    };
    setup.exact_at_station = [at, exact](const unsigned int s, const double t) {
      return exact(at[s][0], t);
    };
    setup.exact_strain = [&problem, exact](const unsigned int p, const double t) {
      return exact(problem.strain_points[p][0], t).strain;
    };
    // The front reaches the middle of the bar at t = L / (2 r).
    if (end_time >= 0.5 * length / r)
      setup.front_time = 0.5 * length / r;
    if (step)
    {
      setup.load = problem.boundary_load[1];
      setup.load *= g * (r * r);
      if (problem.strain_of_boundary_load.size() > 1 &&
          problem.strain_of_boundary_load[1].size() > 0)
      {
        setup.strain_offset = problem.strain_of_boundary_load[1];
        setup.strain_offset *= g;
      }
      setup.u_scale = 2.0 * g * length;
      setup.v_scale = g * r;
      setup.stress_scale = 2.0 * g;
      // The load's work on the uniform strain g x: the energy's scale in every method's units.
      double work = 0.0;
      for (unsigned int i = 0; i < n; ++i)
        work += setup.load[i] * g * problem.coordinates[i][0];
      setup.energy_scale = work > 0.0 ? work : g * g * domain.measure();
      setup.front_behind = g;
    }
    else
    {
      for (unsigned int i = 0; i < n; ++i)
        setup.v0[i] = problem.component(i) == 0 ? -v0 * r : 0.0;
      setup.u_scale = v0 * length;
      setup.v_scale = v0 * r;
      setup.stress_scale = v0;
      setup.front_behind = -v0;
      setup.front_ahead_at_small_x = false;
    }
    return setup;
  }

  if (load == LoadKind::mode)
  {
    if (n > 2500 || mode > n)
      throw InputError("entry 'Load' = mode: mode " + std::to_string(mode) + " of " +
                       std::to_string(n) + " unknowns (dense eigenvectors, at most 2500 unknowns)");
    // Eigenpairs come by increasing real part.
    const Eigenpairs pairs = compute_eigenpairs(problem, true);
    const unsigned int k = mode - 1;
    dealii::Vector<double>& shape = setup.u0;
    if (pairs.values[k].imag() == 0.0 && pairs.values[k].real() > 0.0)
    {
      omega_h = std::sqrt(pairs.values[k].real());
      for (unsigned int i = 0; i < n; ++i)
      {
        shape[i] = pairs.vectors[k][i].real();
        if (std::abs(shape[i]) > std::abs(shape[setup.largest_component]))
          setup.largest_component = i;
      }
      shape /= shape[setup.largest_component];
    }
    dealii::Vector<double> mode_strain(problem.strain_points.size());
    if (!problem.strain_points.empty())
      problem.strain.vmult(mode_strain, shape);
    const double w = omega_h;
    std::vector<double> shape_at_station;
    for (std::size_t s = 0; s < setup.station_weights.size(); ++s)
      shape_at_station.push_back(setup.at_station(shape, s));
    setup.exact_at_station = [shape_at_station, w](const unsigned int s, const double t) {
      WaveState state;
      state.u = std::cos(w * t) * shape_at_station[s];
      state.v = -w * std::sin(w * t) * shape_at_station[s];
      return state;
    };
    setup.exact_strain = [mode_strain, w](const unsigned int p, const double t) {
      return std::cos(w * t) * mode_strain[p];
    };
    setup.measure_period = true;
    setup.v_scale = std::isfinite(w) ? w : 1.0;
    setup.stress_scale = mode_strain.linfty_norm() > 0.0 ? mode_strain.linfty_norm() : 1.0;
    return setup;
  }

  // Initial values given as expressions, and the exact displacement if given.
  Expressions parsed = expressions(domain);
  if (problem.interpolate)
  {
    setup.u0 = problem.interpolate(
        [&](const dealii::Point<dim>& x) { return parsed.displacement->value(x); });
    setup.v0 =
        problem.interpolate([&](const dealii::Point<dim>& x) { return parsed.velocity->value(x); });
  }
  else
    for (unsigned int i = 0; i < n; ++i)
    {
      setup.u0[i] = parsed.displacement->value(problem.coordinates[i], problem.component(i));
      setup.v0[i] = parsed.velocity->value(problem.coordinates[i], problem.component(i));
    }
  setup.u_scale = setup.u0.linfty_norm() > 0.0 ? setup.u0.linfty_norm() : 1.0;
  // The period of u at the first station, from its zero crossings.
  if (compare_with_lowest_mode && !setup.station_weights.empty() &&
      !setup.station_weights[0].empty())
  {
    setup.measure_period = true;
    setup.largest_component =
        std::max_element(
            setup.station_weights[0].begin(), setup.station_weights[0].end(),
            [](const auto& a, const auto& b) { return std::abs(a.second) < std::abs(b.second); })
            ->first;
  }
  std::shared_ptr<dealii::Function<dim, double>> exact = std::move(parsed.exact);
  setup.exact_at_station = [at, exact, none, component](const unsigned int s, const double t) {
    WaveState state{none, none, none};
    if (exact)
    {
      exact->set_time(t);
      state.u = exact->value(at[s], component);
    }
    return state;
  };
  setup.exact_strain = [none](unsigned int, double) { return none; };
  return setup;
}

template <int dim>
StudyOutput TransientStudy<dim>::run(const RunDescription<dim>& run, RunLog& log) const
{
  const Domain<dim>& domain = run.domain;
  const double length = domain.edge_lengths[0];
  const std::vector<dealii::Point<dim>> points = stations(domain);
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
  // transient-field.csv: a block per run (gnuplot's index), a scan per instant.
  std::ostringstream field_table;
  field_table << "run,method,scheme,t,x,stress\n";
  std::vector<std::string> field_titles;
  std::vector<ResultFile> snapshot_files;
  std::vector<std::string> snapshot_plots;
  std::vector<std::string> period_notes;

  // The units of the plotted displacement and stress: g L and g (step), v0 L and v0 (impact).
  const double u_unit = load == LoadKind::step_stress ? end_strain * length
                        : load == LoadKind::impact    ? impact_velocity * length
                                                      : 1.0;
  const double stress_unit = load == LoadKind::step_stress ? end_strain
                             : load == LoadKind::impact    ? impact_velocity
                                                           : 1.0;
  std::ostringstream summary;
  summary << "## Transient, " << load_description() << "\n\n"
          << "Integrated until t = " << end_time
          << " L / c. Errors at the stations of u, v and the stress (sigma / E, from each "
             "method's own gradient: a particle's gradient row, an element's derivative at its "
             "cell's centre) against "
          << (plane_wave()                 ? "d'Alembert's solution"
              : load == LoadKind::mode     ? "cos(omega_h t) times the mode"
              : exact_displacement.empty() ? "nothing (no 'Exact displacement' given)"
                                           : "'Exact displacement'")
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
  // One station's history against time, in the load's units.
  const auto history_plot = [&](const std::string& name, const std::string& title,
                                const std::string& ylabel, const std::string& yrange) {
    GnuplotScript plot(name, title + " against time, " + load_description());
    plot.set("set xlabel \"t c / L\"")
        .set("set xrange [0:" + general(end_time) + "]")
        .set("set ylabel \"" + ylabel + "\"");
    if (!yrange.empty())
      plot.set("set yrange " + yrange);
    return plot;
  };
  const bool step = load == LoadKind::step_stress, impact = load == LoadKind::impact;
  GnuplotScript end_plot = history_plot("transient-end", "Displacement at the first station",
                                        step     ? "u / (g L)"
                                        : impact ? "u / (v0 L / c)"
                                                 : "u",
                                        step                     ? "[-0.5:2.5]"
                                        : impact                 ? "[-1.5:1.5]"
                                        : load == LoadKind::mode ? "[-1.2:1.2]"
                                                                 : "");
  // The stress at the station nearest x = 0 (the fixed end with the default stations).
  const unsigned int stress_station = nearest_to_the_fixed_end(points) + 1;
  GnuplotScript stress_plot =
      history_plot("transient-stress", "Stress at station " + std::to_string(stress_station),
                   step     ? "sigma / sigma_0"
                   : impact ? "sigma / (E v0 / c)"
                            : "sigma / E",
                   step     ? "[-1:3.5]"
                   : impact ? "[-2.5:1.5]"
                            : "");
  unsigned int run_number = 0;

  log.begin("transient", run.methods.size() * schemes.size() * time_steps.size());
  for (const auto& configuration : run.methods)
  {
    const DiscreteProblem<dim> problem = for_configuration(run, configuration, [&] {
      const auto timing = log.stage("transient/" + configuration.label + "/operator");
      return configuration.method->eigenproblem(domain, configuration.method->resolution(domain),
                                                true);
    });
    for_configuration(run, configuration, [&] {
      if (problem.distributed)
        throw InputError("the transient study runs in one process; run it without mpirun");
      if (load == LoadKind::step_stress &&
          (problem.boundary_load.size() < 2 || problem.boundary_load[1].size() == 0))
        throw InputError("its method gives no load of an end stress on the face x = L");
    });
    const HighestEigenvalue highest = [&] {
      const auto timing = log.stage("transient/" + configuration.label + "/dt_crit");
      return highest_eigenvalue(problem);
    }();
    const double dt_crit = 2.0 / std::sqrt(std::abs(highest.value));
    // The configuration's own lowest deformation mode, when asked for: its period 2 pi /
    // omega_1 beside the one measured.
    double period_lowest_mode = std::nan("");
    if (load == LoadKind::initial_value && compare_with_lowest_mode)
    {
      const auto timing = log.stage("transient/" + configuration.label + "/lowest mode");
      const unsigned int n_rigid = domain.exact_spectrum().n_rigid_modes();
      const double k = dealii::numbers::PI / domain.characteristic_length();
      const Eigenpairs lowest = for_configuration(run, configuration, [&] {
        return arpack_eigenpairs(problem, std::min(n_rigid + 4, problem.size() - 3), -0.5 * k * k);
      });
      if (lowest.values.size() > n_rigid && lowest.values[n_rigid].real() > 0.0)
        period_lowest_mode = 2.0 * pi / std::sqrt(lowest.values[n_rigid].real());
    }
    double omega_h = std::nan("");
    const TransientSetup<dim> setup = for_configuration(
        run, configuration, [&] { return setup_of(problem, domain, points, omega_h); });
    const bool released = load != LoadKind::mode || std::isfinite(omega_h);

    for (const auto& [scheme, time_step] : variants())
    {
      const std::string scheme_name = scheme_names().name(scheme);
      ++run_number;
      const double dt = absolute_time_step ? time_step : time_step * dt_crit;
      if (scheme == TimeScheme::central_difference && dt > dt_crit && !allow_unstable)
        for_configuration(run, configuration, [&] {
          throw InputError("'Time step' = " + general(dt) +
                           " L / c is above its dt_crit = " + general(dt_crit) +
                           " for central differences; set 'Allow unstable' = true to run it "
                           "anyway");
        });
      // The phase per step of a mode omega_h, and the period it makes.
      const double theta = scheme == TimeScheme::central_difference
                               ? 2.0 * std::asin(std::min(1.0, omega_h * dt / 2.0))
                               : 2.0 * std::atan(omega_h * dt / 2.0);
      // None for a mode not released, nor above central differences' limit omega_h dt = 2.
      const bool periodic = load == LoadKind::mode && std::isfinite(omega_h) &&
                            (scheme == TimeScheme::average_acceleration || omega_h * dt <= 2.0);
      const double period_predicted = periodic ? 2.0 * pi * dt / theta : std::nan("");
      TransientResult result;
      if (released)
      {
        const auto timing = log.stage("transient/" + configuration.label + "/" + scheme_name);
        result = integrate(setup, scheme, dt);
      }
      else
      {
        result.stable = false;
        result.rows.resize(points.size());
      }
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
          (time_steps.size() > 1 ? ", " + general(dt / dt_crit) + " dt_crit" : "") + ")";
      if (dim == 1 && field_rows > 1)
      {
        // gnuplot counts a block only if it holds a line: a run not made gets one of NaN.
        if (result.field.empty())
          field_table << run_number << ',' << configuration.label << ',' << scheme_name
                      << ",nan,nan,nan\n";
        for (const auto& [t, strain] : result.field)
        {
          for (unsigned int p = 0; p < strain.size(); ++p)
            field_table << run_number << ',' << configuration.label << ',' << scheme_name << ','
                        << csv_number(t) << ',' << csv_number(problem.strain_points[p][0]) << ','
                        << csv_number(strain[p]) << '\n';
          field_table << '\n';
        }
        field_table << "\n\n";
        field_titles.push_back(title + (!released ? ", not run"
                                        : stable  ? ""
                                                  : ", stopped: unstable"));
      }
      if (!result.snapshots.empty() && problem.field_output)
      {
        std::vector<std::pair<double, std::string>> series;
        std::vector<Field> panels;
        std::vector<double> values(problem.size());
        // Colours in units of the largest displacement after the start: a spreading pulse
        // stays visible.
        double scale = 0.0;
        for (const auto& [t, u] : result.snapshots)
          if (t > 0.0)
            scale = std::max(scale, u.linfty_norm());
        if (!(scale > 0.0))
          scale = setup.u_scale;
        for (std::size_t k = 0; k < result.snapshots.size(); ++k)
        {
          const auto& [t, u] = result.snapshots[k];
          const std::string name =
              "transient-" + std::to_string(run_number) + "-" + std::to_string(k + 1);
          for (unsigned int i = 0; i < values.size(); ++i)
            values[i] = u[i] / scale;
          for (auto& file :
               problem.field_output->vtu(name, {{"u", std::vector<double>(u.begin(), u.end())}}))
            snapshot_files.push_back(std::move(file));
          series.emplace_back(t, name + ".vtu");
          panels.push_back(
              {"t" + std::to_string(k + 1), values, configuration.label + ", t = " + general(t)});
        }
        std::ostringstream pvd;
        dealii::DataOutBase::write_pvd_record(pvd, series);
        snapshot_files.push_back({"transient-" + std::to_string(run_number) + ".pvd", pvd.str()});
        const std::string sheet = "transient-snapshots-" + std::to_string(run_number);
        std::vector<ResultFile> sheet_files;
        if constexpr (dim > 1)
          if (problem.n_components > 1)
            sheet_files = deformed_sheet(sheet, title + (stable ? "" : ", stopped: unstable"),
                                         problem.coordinates, problem.components, panels);
        if (sheet_files.empty())
          sheet_files =
              contact_sheet(sheet,
                            title + ": u / " + general(scale) + " (colours clipped at 1)" +
                                (stable ? "" : ", stopped: unstable"),
                            problem.coordinates, panels);
        for (auto& file : sheet_files)
          snapshot_files.push_back(std::move(file));
        snapshot_plots.push_back(sheet);
      }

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
        period_notes.push_back(configuration.label + ", " + scheme_name +
                               ": the period of u at "
                               "station 1 is " +
                               (stable ? general(result.period_measured) : std::string("-")) +
                               ", 2 pi / omega_1 of its lowest mode " +
                               general(period_lowest_mode) + " (relative difference " +
                               general(result.period_measured / period_lowest_mode - 1.0) + ")");
      const auto shown = [&](const double value) {
        return stable && std::isfinite(value) ? general(value) : std::string("-");
      };
      summary << "| " << configuration.label << " | " << scheme_name << " | " << problem.size()
              << " | " << dt / dt_crit << " | " << result.steps << " | "
              << shown(result.u_error_max) << " | " << shown(result.u_error_l2) << " | "
              << shown(result.stress_error_l2) << " | " << shown(result.stress_overshoot) << " | "
              << shown(result.front_width) << " | "
              << (problem.symmetric ? shown(result.energy_drift) : "-") << " | "
              << (!released ? "not run: the mode's eigenvalue is not real and positive"
                  : stable  ? "yes"
                            : "no: grew without bound, stopped at t = " + general(result.end_time))
              << " |\n";

      const std::string run_rows = "column(\"run\") == " + std::to_string(run_number);
      const std::string at_end = run_rows + " && column(\"station\") == 1";
      const std::string at_stress =
          run_rows + " && column(\"station\") == " + std::to_string(stress_station);
      if (run_number == 1)
      {
        if (load != LoadKind::initial_value || !exact_displacement.empty())
          end_plot.curve("transient.csv",
                         "\"t\":(" + at_end + " ? column(\"u_exact\") / " + general(u_unit) +
                             " : 1/0)",
                         "with lines lw 3 lc rgb \"#bbbbbb\"", "exact");
        if (load != LoadKind::initial_value)
          stress_plot.curve("transient.csv",
                            "\"t\":(" + at_stress + " ? column(\"stress_exact\") / " +
                                general(stress_unit) + " : 1/0)",
                            "with lines lw 3 lc rgb \"#bbbbbb\"", "exact");
      }
      end_plot.curve("transient.csv",
                     "\"t\":(" + at_end + " ? column(\"u\") / " + general(u_unit) + " : 1/0)",
                     "with lines", title);
      stress_plot.curve("transient.csv",
                        "\"t\":(" + at_stress + " ? column(\"stress\") / " + general(stress_unit) +
                            " : 1/0)",
                        "with lines", title);
      std::ostringstream line;
      line << configuration.label << ", " << scheme_name << ": " << result.steps << " steps of "
           << dt / dt_crit << " dt_crit, "
           << (!released                        ? "not run"
               : !stable                        ? "unstable"
               : std::isnan(result.u_error_max) ? "no exact solution"
                                                : "max error " + general(result.u_error_max));
      log.step_done(line.str());
    }
  }
  StudyOutput output;
  output.files = {{"transient.csv", history.str()},
                  {"transient-summary.csv", summary_table.str()},
                  {end_plot.file_name(), end_plot.str()},
                  {stress_plot.file_name(), stress_plot.str()}};
  output.plots = {end_plot.name(), stress_plot.name()};
  if (!field_titles.empty())
  {
    output.files.push_back({"transient-field.csv", field_table.str()});
    output.files.push_back({"transient-xt.gp", xt_script(field_titles, stress_unit,
                                                         load == LoadKind::step_stress ? "sigma_0"
                                                         : load == LoadKind::impact ? "(E v0 / c)"
                                                                                    : "E",
                                                         plane_wave(), length, end_time)});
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

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/solvers/time_integrator.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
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

/// The step load of formulas section 10 on a body fixed at x = 0 and pulled at x = L with the
/// strain g from t = 0 (other faces free): the plane wave of d'Alembert, with c = 1,
/// u(x, t) = g sum_k (-1)^k [R(t - 2k L - (L - x)) - R(t - 2k L - (L + x))], R(s) = max(s, 0).
double
step_load_displacement(const double g, const double length, const double x, const double t_total)
{
  const auto ramp = [](const double s) { return s > 0.0 ? s : 0.0; };
  // Periodic with the bar's fundamental period 4 L / c: one period of the series suffices.
  const double period = 4.0 * length;
  const double t = t_total - period * std::floor(t_total / period);
  double u = 0.0;
  for (unsigned int k = 0; 2.0 * k * length < t; ++k)
    u += (k % 2 == 0 ? 1.0 : -1.0) *
         (ramp(t - 2.0 * k * length - (length - x)) - ramp(t - 2.0 * k * length - (length + x)));
  return g * u;
}

/// The `transient` study: B u'' + A u = f(t) of every method configuration integrated in time
/// (formulas section 10) under a step end stress, against d'Alembert's solution at stations.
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
    declare_entry(prm, "Load", "step-stress", dealii::Patterns::Selection("step-stress|mode"),
                  "step-stress: the end x = L pulled with sigma_0 = E g from t = 0 (see 'End "
                  "strain'), against d'Alembert's solution; mode: the configuration's own "
                  "discrete mode 'Mode' (by increasing omega_h, largest value 1) released from "
                  "rest, against cos(omega_h t) times it, with the period each scheme predicts "
                  "and the one measured.");
    declare_entry(prm, "Mode", "1", dealii::Patterns::Integer(1),
                  "With 'Load' = mode: which discrete mode (at most 2500 unknowns: the "
                  "eigenvectors are dense LAPACK's).");
    declare_entry(prm, "End strain", "0.01", PositiveDouble(),
                  "g = sigma_0 / E (sigma_0 / T on a membrane): the end x = L is pulled with the "
                  "stress sigma_0 from t = 0; the body must be fixed at x = 0 and free at x = L.");
    declare_entry(prm, "Stations", "", dealii::Patterns::Anything(),
                  "Points where u and v are recorded, separated by ';', each with its coordinates "
                  "separated by spaces (in 1D a position on the bar); the nearest node or particle "
                  "is taken. Empty: the centre of the face x = L.");
    declare_entry(prm, "Allow unstable", "false", dealii::Patterns::Bool(),
                  "Run central differences above dt_crit (the run then grows without bound and is "
                  "reported unstable) instead of refusing the time step.");
    declare_entry(prm, "Rows per station", "400", dealii::Patterns::Integer(2),
                  "How many instants of each run transient.csv keeps per station (evenly spaced "
                  "in steps, the last one included).");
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
    end_strain = prm.get_double("End strain");
    mode_load = prm.get("Load") == "mode";
    mode = prm.get_integer("Mode");
    allow_unstable = prm.get_bool("Allow unstable");
    rows_per_station = prm.get_integer("Rows per station");
    station_text = prm.get("Stations");
  }

  void check(const RunDescription<dim>& run) const override
  {
    if (!(end_time > 0.0))
      throw InputError("entry 'End time' = " + std::to_string(end_time) +
                       ": the run must last a positive time (in units of L / c)");
    const Domain<dim>& domain = run.domain;
    bool pulled_bar = domain.shape == Shape::box &&
                      domain.condition(0) == BoundaryCondition::fixed &&
                      domain.condition(1) == BoundaryCondition::free;
    for (unsigned int part = 2; part < 2 * dim; ++part)
      pulled_bar = pulled_bar && domain.condition(part) == BoundaryCondition::free;
    if (!pulled_bar && !mode_load)
      throw InputError("entry 'End strain': the step end stress needs a box fixed at x = 0 and "
                       "free elsewhere (the domain is " +
                       domain.description() + ")");
    for (const double time_step : time_steps)
      if (!absolute_time_step && time_step > 1.0 && !allow_unstable &&
          std::count(schemes.begin(), schemes.end(), TimeScheme::central_difference) > 0)
        throw InputError("entry 'Time step' = " + general(time_step) +
                         " of dt_crit: central differences are unstable above dt_crit; set "
                         "'Allow unstable' = true to run it anyway");
    stations(domain);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    const Domain<dim>& domain = run.domain;
    const double length = domain.edge_lengths[0];
    const double g = end_strain;
    const std::vector<dealii::Point<dim>> points = stations(domain);
    CsvTable history({"run", "method", "scheme", "t", "station", "x", "u", "v", "u_exact"});
    CsvTable summary_table({"run", "method", "scheme", "N", "dt", "dt_crit", "steps", "error_max",
                            "error_l2", "energy_drift", "stable", "omega_h", "period_predicted",
                            "period_measured"});
    unsigned int run_number = 0;
    std::ostringstream summary;
    if (mode_load)
      summary << "## Transient, discrete mode " << mode << " released from rest\n\n"
              << "Each configuration's own mode " << mode
              << " (largest value 1) integrated until t = " << end_time
              << " L / c; errors of u at the stations against cos(omega_h t) times the mode, "
                 "the period measured from the zero crossings at its largest component against "
                 "the one each scheme predicts, 2 pi dt / theta with theta = 2 arcsin(omega_h "
                 "dt / 2) (central differences) or 2 arctan(omega_h dt / 2) (average "
                 "acceleration). Data: [transient.csv](transient.csv), "
                 "[transient-summary.csv](transient-summary.csv).\n\n"
              << "| method | scheme | N | dt / dt_crit | steps | max error | L2 error | energy "
                 "drift | stable |\n|---|---|---|---|---|---|---|---|---|\n";
    else
      summary << "## Transient, step end stress\n\n"
              << "The end x = L pulled with sigma_0 = " << g
              << " E from t = 0, the end x = 0 fixed, until t = " << end_time
              << " L / c; errors of u at the stations against d'Alembert's solution, relative to "
                 "2 g L (the largest end displacement). The energy drift is the largest change of "
                 "1/2 v^T B v + 1/2 u^T A u - f^T u over g^2 |body|, for symmetric operators (a "
                 "collocation operator conserves no such energy). A run whose energy leaves that "
                 "scale a thousandfold is stopped and reported unstable. Data: "
                 "[transient.csv](transient.csv), [transient-summary.csv](transient-summary.csv)."
                 "\n\n"
              << "| method | scheme | N | dt / dt_crit | steps | max error | L2 error | energy "
                 "drift | stable |\n|---|---|---|---|---|---|---|---|---|\n";
    GnuplotScript plot("transient-end", std::string("Displacement at the first station against "
                                                    "time, ") +
                                            (mode_load ? "a discrete mode" : "step end stress"));
    plot.set("set xlabel \"t c / L\"")
        .set(mode_load ? "set ylabel \"u\"" : "set ylabel \"u / (g L)\"")
        .set(mode_load ? "set yrange [-1.2:1.2]" : "set yrange [-0.5:2.5]");
    // The plotted displacement's unit.
    const double unit = mode_load ? 1.0 : g * length;
    bool exact_drawn = false;

    log.begin("transient", run.methods.size() * schemes.size() * time_steps.size());
    for (const auto& configuration : run.methods)
    {
      const DiscreteProblem<dim> problem = for_configuration(run, configuration, [&] {
        const auto timing = log.stage("transient/" + configuration.label + "/operator");
        return configuration.method->eigenproblem(domain, configuration.method->resolution(domain));
      });
      for_configuration(run, configuration, [&] {
        if (problem.distributed)
          throw InputError("the transient study runs in one process; run it without mpirun");
        if (!mode_load &&
            (problem.boundary_load.size() < 2 || problem.boundary_load[1].size() == 0))
          throw InputError("its method gives no load of an end stress (mirror particles take "
                           "Neumann data through their images); use 'Boundary treatment' = "
                           "truncated");
      });
      const HighestEigenvalue highest = [&] {
        const auto timing = log.stage("transient/" + configuration.label + "/dt_crit");
        return highest_eigenvalue(problem);
      }();
      const double dt_crit = 2.0 / std::sqrt(std::abs(highest.value));
      const dealii::Vector<double> load_vector =
          mode_load ? dealii::Vector<double>(problem.size()) : problem.boundary_load[1];

      // With 'Load' = mode: the mode, largest value 1, and omega_h; NaN for a mode whose
      // eigenvalue is not real and positive (no standing wave: the run is reported, not made).
      dealii::Vector<double> initial(problem.size());
      double omega_h = std::nan("");
      unsigned int largest_component = 0;
      if (mode_load)
        for_configuration(run, configuration, [&] {
          if (problem.size() > 2500 || mode > problem.size())
            throw InputError("entry 'Load' = mode: mode " + std::to_string(mode) + " of " +
                             std::to_string(problem.size()) +
                             " unknowns (dense eigenvectors, at most 2500 unknowns)");
          // Eigenpairs come by increasing real part.
          const Eigenpairs pairs = compute_eigenpairs(problem, true);
          const unsigned int k = mode - 1;
          if (pairs.values[k].imag() != 0.0 || !(pairs.values[k].real() > 0.0))
            return;
          omega_h = std::sqrt(pairs.values[k].real());
          for (unsigned int i = 0; i < problem.size(); ++i)
          {
            initial[i] = pairs.vectors[k][i].real();
            if (std::abs(initial[i]) > std::abs(initial[largest_component]))
              largest_component = i;
          }
          initial /= initial[largest_component];
        });

      // The unknown nearest each station.
      std::vector<unsigned int> nearest(points.size(), 0);
      for (std::size_t s = 0; s < points.size(); ++s)
        for (unsigned int i = 0; i < problem.size(); ++i)
          if (problem.coordinates[i].distance(points[s]) <
              problem.coordinates[nearest[s]].distance(points[s]))
            nearest[s] = i;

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
        const LoadFunction load = [&](double, dealii::Vector<double>& f) {
          f = load_vector;
          f *= g;
        };
        TimeIntegrator integrator(problem, scheme, dt, mode_load ? LoadFunction() : load);
        const unsigned int n = problem.size();
        const bool released = !mode_load || std::isfinite(omega_h);
        integrator.start(mode_load ? initial : dealii::Vector<double>(n),
                         dealii::Vector<double>(n));
        // The phase per step of a mode omega_h, and the period it makes.
        const double theta = scheme == TimeScheme::central_difference
                                 ? 2.0 * std::asin(std::min(1.0, omega_h * dt / 2.0))
                                 : 2.0 * std::atan(omega_h * dt / 2.0);
        const double period_predicted = mode_load ? 2.0 * pi * dt / theta : std::nan("");
        std::vector<double> crossings;
        double previous = integrator.displacement()[largest_component];
        const unsigned int steps = std::ceil(end_time / dt - 1e-9);
        const unsigned int stride = std::max(1u, steps / (rows_per_station - 1));

        // The energy with the load's potential, conserved by the exact solution; its scale
        // the strain energy of the uniform strain g.
        const auto total_energy = [&] {
          return integrator.energy() - g * (load_vector * integrator.displacement());
        };
        const double scale =
            mode_load ? std::max(integrator.energy(), 1e-300) : g * g * domain.measure();
        const double initial_energy = total_energy();
        double error_max = 0.0, error_square_sum = 0.0, drift = 0.0;
        unsigned int samples = 0;
        bool stable = released;
        // transient.csv's rows of this run, station by station (gnuplot draws a line through
        // consecutive rows only).
        struct Row
        {
          double t, x, u, v, exact;
        };
        std::vector<std::vector<Row>> rows(points.size());
        const auto record = [&](const bool row) {
          for (std::size_t s = 0; s < points.size(); ++s)
          {
            const unsigned int i = nearest[s];
            const double x = problem.coordinates[i][0];
            const double exact = mode_load
                                     ? std::cos(omega_h * integrator.time()) * initial[i]
                                     : step_load_displacement(g, length, x, integrator.time());
            const double u = integrator.displacement()[i];
            const double error = std::abs(u - exact) / (mode_load ? 1.0 : 2.0 * g * length);
            error_max = std::max(error_max, error);
            error_square_sum += error * error;
            ++samples;
            if (row)
              rows[s].push_back({integrator.time(), x, u, integrator.velocity()[i], exact});
          }
        };
        {
          const auto timing = log.stage("transient/" + configuration.label + "/" + scheme_name);
          if (released)
            record(true);
          while (released && integrator.steps() < steps)
          {
            integrator.step();
            // Zero crossings of the mode's largest component, interpolated linearly.
            const double current = integrator.displacement()[largest_component];
            if (mode_load && (previous < 0.0) != (current < 0.0))
              crossings.push_back(integrator.time() - dt * current / (current - previous));
            previous = current;
            const double energy = total_energy();
            // A run that grows without bound is stopped, never written out as inf or NaN.
            if (!integrator.finite() || std::abs(energy - initial_energy) > 1e3 * scale)
            {
              stable = false;
              break;
            }
            if (problem.symmetric)
              drift = std::max(drift, std::abs(energy - initial_energy) / scale);
            const bool row = integrator.steps() % stride == 0 || integrator.steps() == steps;
            record(row);
          }
        }
        for (std::size_t s = 0; s < points.size(); ++s)
          for (const Row& row : rows[s])
            history.new_row()
                .add(run_number)
                .add(configuration.label)
                .add(scheme_name)
                .add(row.t)
                .add(static_cast<unsigned int>(s + 1))
                .add(row.x)
                .add(row.u)
                .add(row.v)
                .add(row.exact);
        const double error_l2 = std::sqrt(error_square_sum / std::max(samples, 1u));
        // Consecutive crossings are half a period apart.
        const double period_measured =
            crossings.size() >= 2
                ? 2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1)
                : std::nan("");
        summary_table.new_row()
            .add(run_number)
            .add(configuration.label)
            .add(scheme_name)
            .add(problem.size())
            .add(dt)
            .add(dt_crit)
            .add(integrator.steps())
            .add(stable ? error_max : std::nan(""))
            .add(stable ? error_l2 : std::nan(""))
            .add(stable && problem.symmetric ? drift : std::nan(""))
            .add(stable ? 1u : 0u)
            .add(omega_h)
            .add(period_predicted)
            .add(stable ? period_measured : std::nan(""));
        summary << "| " << configuration.label << " | " << scheme_name << " | " << problem.size()
                << " | " << dt / dt_crit << " | " << integrator.steps() << " | "
                << (stable ? general(error_max) : "-") << " | "
                << (stable ? general(error_l2) : "-") << " | "
                << (stable && problem.symmetric ? general(drift) : "-") << " | "
                << (!released ? "not run: the mode's eigenvalue is not real and positive"
                    : stable
                        ? "yes"
                        : "no: grew without bound, stopped at t = " + general(integrator.time()))
                << " |\n";
        const std::string select =
            "column(\"run\") == " + std::to_string(run_number) + " && column(\"station\") == 1";
        if (!exact_drawn)
        {
          plot.curve("transient.csv",
                     "\"t\":(" + select + " ? column(\"u_exact\") / " + general(unit) + " : 1/0)",
                     "with lines lw 3 lc rgb \"#bbbbbb\"", "exact (d'Alembert)");
          exact_drawn = true;
        }
        plot.curve(
            "transient.csv", "\"t\":(" + select + " ? column(\"u\") / " + general(unit) + " : 1/0)",
            "with lines",
            configuration.label + " (" + scheme_name +
                (time_steps.size() > 1 ? ", " + general(dt / dt_crit) + " dt_crit" : "") + ")");
        std::ostringstream line;
        line << configuration.label << ", " << scheme_name << ": " << integrator.steps()
             << " steps of " << dt / dt_crit << " dt_crit, "
             << (stable ? "max error " + general(error_max) : "unstable");
        log.step_done(line.str());
      }
    }
    StudyOutput output;
    output.files = {{"transient.csv", history.str()},
                    {"transient-summary.csv", summary_table.str()},
                    {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

private:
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
  double end_strain = 0.01;
  bool mode_load = false;
  unsigned int mode = 1;
  bool allow_unstable = false;
  unsigned int rows_per_station = 400;
  std::string station_text;
};
} // namespace

SPHFEM_REGISTER_STUDY(TransientStudy,
                      "transient",
                      "B u'' + A u = f(t) integrated in time under a step end stress, by central "
                      "differences or Newmark's average acceleration, against d'Alembert's "
                      "solution; transient.csv and transient-summary.csv")
} // namespace sphfem

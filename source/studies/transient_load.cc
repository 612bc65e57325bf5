#include "transient_load.h"

#include <sphfem/core/equation.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/number_text.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/plane_wave.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <memory>

namespace sphfem
{
namespace
{
const SelectionTable<LoadKind>& load_names()
{
  static const SelectionTable<LoadKind> names{{"step-stress", LoadKind::step_stress},
                                              {"impact", LoadKind::impact},
                                              {"mode", LoadKind::mode},
                                              {"initial-value", LoadKind::initial_value}};
  return names;
}

/// The parsed initial values and exact solution of 'Load' = initial-value (the exact one null
/// if not given); throws InputError naming the entry.
template <int dim>
struct Expressions
{
  std::unique_ptr<dealii::Function<dim, double>> displacement, velocity, exact;
};

template <int dim>
Expressions<dim> parse_expressions(const Domain<dim>& domain,
                                   const std::string& displacement,
                                   const std::string& velocity,
                                   const std::string& exact)
{
  const unsigned int n = domain.n_components();
  Expressions<dim> parsed;
  parsed.displacement = parse_expression(displacement, domain, "Initial displacement", n);
  parsed.velocity = parse_expression(velocity, domain, "Initial velocity", n);
  if (!dealii::Utilities::trim(exact).empty())
    parsed.exact = parse_expression(exact, domain, "Exact displacement", n, true);
  return parsed;
}
} // namespace

template <int dim>
void TransientLoad<dim>::declare_parameters(dealii::ParameterHandler& prm)
{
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
}

template <int dim>
void TransientLoad<dim>::parse_parameters(dealii::ParameterHandler& prm)
{
  load = load_names().value(prm.get("Load"));
  mode = prm.get_integer("Mode");
  end_strain = prm.get_double("End strain");
  impact_velocity = prm.get_double("Impact velocity");
  initial_displacement = prm.get("Initial displacement");
  initial_velocity = prm.get("Initial velocity");
  exact_displacement = prm.get("Exact displacement");
}

template <int dim>
void TransientLoad<dim>::check(const Domain<dim>& domain) const
{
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
  if (load == LoadKind::initial_value)
    parse_expressions(domain, initial_displacement, initial_velocity, exact_displacement);
}

template <int dim>
bool TransientLoad<dim>::has_exact_solution() const
{
  return load != LoadKind::initial_value || !exact_displacement.empty();
}

template <int dim>
std::string TransientLoad<dim>::description() const
{
  switch (load)
  {
  case LoadKind::step_stress:
    return "step end stress sigma_0 = " + printed(end_strain) + " E";
  case LoadKind::impact:
    return "impact on a rigid wall at v0 = " + printed(impact_velocity) + " c";
  case LoadKind::mode:
    return "discrete mode " + std::to_string(mode) + " released from rest";
  case LoadKind::initial_value:
    break;
  }
  return "initial values";
}

template <int dim>
std::string TransientLoad<dim>::reference_description() const
{
  return plane_wave()                 ? "d'Alembert's solution"
         : load == LoadKind::mode     ? "cos(omega_h t) times the mode"
         : exact_displacement.empty() ? "nothing (no 'Exact displacement' given)"
                                      : "'Exact displacement'";
}

template <int dim>
TransientPlotUnits TransientLoad<dim>::plot_units(const double length) const
{
  TransientPlotUnits units;
  switch (load)
  {
  case LoadKind::step_stress:
    units = {end_strain * length, end_strain,   "u / (g L)", "sigma / sigma_0",
             "sigma_0",           "[-0.5:2.5]", "[-1:3.5]"};
    break;
  case LoadKind::impact:
    units = {impact_velocity * length,
             impact_velocity,
             "u / (v0 L / c)",
             "sigma / (E v0 / c)",
             "(E v0 / c)",
             "[-1.5:1.5]",
             "[-2.5:1.5]"};
    break;
  case LoadKind::mode:
    units = {1.0, 1.0, "u", "sigma / E", "E", "[-1.2:1.2]", ""};
    break;
  case LoadKind::initial_value:
    units = {1.0, 1.0, "u", "sigma / E", "E", "", ""};
    break;
  }
  return units;
}

template <int dim>
void TransientLoad<dim>::apply(const DiscreteProblem<dim>& problem,
                               const Domain<dim>& domain,
                               const unsigned int component,
                               const bool measure_period,
                               TransientSetup<dim>& setup,
                               double& omega_h) const
{
  omega_h = std::nan("");
  if (plane_wave())
    apply_plane_wave(problem, domain, setup);
  else if (load == LoadKind::mode)
    apply_mode(problem, setup, omega_h);
  else
    apply_initial_values(problem, domain, component, measure_period, setup);
}

template <int dim>
void TransientLoad<dim>::apply_plane_wave(const DiscreteProblem<dim>& problem,
                                          const Domain<dim>& domain,
                                          TransientSetup<dim>& setup) const
{
  const double length = domain.edge_lengths[0];
  const unsigned int n = problem.size();
  const std::vector<dealii::Point<dim>>& at = setup.station_points;
  const FixedFreeBar bar(length);
  const bool step = load == LoadKind::step_stress;
  const double g = end_strain, v0 = impact_velocity;
  // The plane wave travels at r = c_L / c (elasticity: the P wave's c_P / c_S); its strain g
  // needs the stress g r^2 (rho c^2 units: (lambda + 2 mu) / mu).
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
  if (setup.end_time >= 0.5 * length / r)
    setup.front_time = 0.5 * length / r;
  if (step)
  {
    setup.load = problem.boundary_load[1];
    setup.load *= g * (r * r);
    if (problem.strain_of_boundary_load.size() > 1 && problem.strain_of_boundary_load[1].size() > 0)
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
}

template <int dim>
void TransientLoad<dim>::apply_mode(const DiscreteProblem<dim>& problem,
                                    TransientSetup<dim>& setup,
                                    double& omega_h) const
{
  const unsigned int n = problem.size();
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
}

template <int dim>
void TransientLoad<dim>::apply_initial_values(const DiscreteProblem<dim>& problem,
                                              const Domain<dim>& domain,
                                              const unsigned int component,
                                              const bool measure_period,
                                              TransientSetup<dim>& setup) const
{
  const unsigned int n = problem.size();
  Expressions<dim> parsed =
      parse_expressions(domain, initial_displacement, initial_velocity, exact_displacement);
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
  if (measure_period && !setup.station_weights.empty() && !setup.station_weights[0].empty())
  {
    setup.measure_period = true;
    setup.largest_component =
        std::max_element(
            setup.station_weights[0].begin(), setup.station_weights[0].end(),
            [](const auto& a, const auto& b) { return std::abs(a.second) < std::abs(b.second); })
            ->first;
  }
  const double none = std::nan("");
  const std::vector<dealii::Point<dim>>& at = setup.station_points;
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
}

template class TransientLoad<1>;
template class TransientLoad<2>;
template class TransientLoad<3>;
} // namespace sphfem

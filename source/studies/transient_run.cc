#include <sphfem/studies/transient_run.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <map>

namespace sphfem
{
namespace
{
/// Row `row` of `matrix` times `u`.
double row_times(const dealii::SparseMatrix<double>& matrix,
                 const unsigned int row,
                 const dealii::Vector<double>& u)
{
  double sum = 0.0;
  for (auto entry = matrix.begin(row); entry != matrix.end(row); ++entry)
    sum += entry->value() * u[entry->column()];
  return sum;
}

/// The 10%-90% width of a front along x, in units of `spacing`: the strains at `points`
/// averaged over points of equal x, scaled to 0 on the side the front has not reached
/// (`ahead`, at small x if `ahead_at_small_x`) and 1 behind it, and scanned from the side
/// ahead for the first rise through 0.1 and through 0.9 (linear between points). NaN if the
/// profile never rises through both.
template <int dim>
double front_width(const std::vector<dealii::Point<dim>>& points,
                   const dealii::Vector<double>& strain,
                   const double ahead,
                   const double behind,
                   const bool ahead_at_small_x,
                   const double spacing)
{
  std::map<double, std::pair<double, unsigned int>> by_x;
  const double tolerance = 1e-9 * spacing;
  for (unsigned int i = 0; i < points.size(); ++i)
  {
    const double x = std::round(points[i][0] / tolerance) * tolerance;
    by_x[x].first += strain[i];
    ++by_x[x].second;
  }
  std::vector<std::pair<double, double>> profile;
  for (const auto& [x, sum] : by_x)
    profile.emplace_back(x, (sum.first / sum.second - ahead) / (behind - ahead));
  if (!ahead_at_small_x)
    std::reverse(profile.begin(), profile.end());
  const auto first_rise = [&](const double level) {
    for (std::size_t k = 1; k < profile.size(); ++k)
      if (profile[k].second >= level && profile[k - 1].second < level)
        return profile[k - 1].first + (level - profile[k - 1].second) /
                                          (profile[k].second - profile[k - 1].second) *
                                          (profile[k].first - profile[k - 1].first);
    return std::nan("");
  };
  return std::abs(first_rise(0.9) - first_rise(0.1)) / spacing;
}

} // namespace

/// Integrates one run and measures it against the exact solution; a run whose energy leaves
/// its scale a thousandfold, or that is no longer finite, is stopped and reported unstable.
template <int dim>
TransientResult
integrate(const TransientSetup<dim>& setup, const TimeScheme scheme, const double dt)
{
  const DiscreteProblem<dim>& problem = *setup.problem;
  const LoadFunction load_function =
      setup.load.size() == 0
          ? LoadFunction()
          : LoadFunction([&](double, dealii::Vector<double>& f) { f = setup.load; });
  TimeIntegrator integrator(problem, scheme, dt, load_function);
  integrator.start(setup.u0, setup.v0);
  const dealii::Vector<double>& u = integrator.displacement();
  const bool has_strain = !problem.strain_points.empty();
  const std::size_t n_stations = setup.station_weights.size();

  TransientResult result;
  result.rows.resize(n_stations);
  AssertThrow(setup.rows_per_station >= 2,
              dealii::ExcMessage("a station's rows include the first and the last instant"));
  const unsigned int steps = std::ceil(setup.end_time / dt - 1e-9);
  const unsigned int stride = std::max(1u, steps / (setup.rows_per_station - 1));
  const unsigned int field_stride =
      setup.field_rows > 1 && has_strain ? std::max(1u, steps / (setup.field_rows - 1)) : 0;

  // The energy with the load's potential, conserved by the exact solution.
  const auto total_energy = [&] {
    return integrator.energy() - (setup.load.size() > 0 ? setup.load * u : 0.0);
  };
  const double initial_energy = total_energy();
  const double energy_scale =
      setup.energy_scale > 0.0 ? setup.energy_scale : std::max(std::abs(initial_energy), 1e-300);

  const auto strain_field = [&] {
    dealii::Vector<double> strain(setup.problem->strain_points.size());
    problem.strain.vmult(strain, u);
    if (setup.strain_offset.size() > 0)
      strain += setup.strain_offset;
    return strain;
  };
  struct ErrorSum
  {
    double max = 0.0, square_sum = 0.0;
    unsigned int count = 0;
    void add(const double error)
    {
      if (!std::isfinite(error))
        return;
      max = std::max(max, error);
      square_sum += error * error;
      ++count;
    }
    double l2() const { return count > 0 ? std::sqrt(square_sum / count) : std::nan(""); }
    double maximum() const { return count > 0 ? max : std::nan(""); }
  } u_error, v_error, stress_error;
  std::vector<double> largest_stress(n_stations, 0.0), largest_exact_stress(n_stations, 0.0);

  const auto record = [&](const bool row) {
    const double t = integrator.time();
    for (std::size_t s = 0; s < n_stations; ++s)
    {
      const WaveState exact = setup.exact_at_station(s, t);
      const double u_s = setup.at_station(u, s), v_s = setup.at_station(integrator.velocity(), s);
      u_error.add(std::abs(u_s - exact.u) / setup.u_scale);
      v_error.add(std::abs(v_s - exact.v) / setup.v_scale);
      TransientResult::Row values{t,
                                  setup.station_points[s][0],
                                  u_s,
                                  v_s,
                                  exact.u,
                                  exact.v,
                                  std::nan(""),
                                  std::nan(""),
                                  std::nan("")};
      if (has_strain)
      {
        const unsigned int p = setup.station_strain_point[s];
        values.x_stress = problem.strain_points[p][0];
        values.stress = row_times(problem.strain, p, u) +
                        (setup.strain_offset.size() > 0 ? setup.strain_offset[p] : 0.0);
        values.stress_exact = setup.exact_strain(p, t);
        stress_error.add(std::abs(values.stress - values.stress_exact) / setup.stress_scale);
        largest_stress[s] = std::max(largest_stress[s], std::abs(values.stress));
        if (std::isfinite(values.stress_exact))
          largest_exact_stress[s] =
              std::max(largest_exact_stress[s], std::abs(values.stress_exact));
      }
      if (row)
        result.rows[s].push_back(values);
    }
    if (field_stride > 0 && (integrator.steps() % field_stride == 0 || integrator.steps() == steps))
      result.field.emplace_back(t, strain_field());
    if (has_strain && std::isfinite(setup.front_time) && std::isnan(result.front_width) &&
        t >= setup.front_time - 0.5 * dt)
      result.front_width =
          front_width(problem.strain_points, strain_field(), setup.front_ahead, setup.front_behind,
                      setup.front_ahead_at_small_x, setup.spacing);
    while (result.snapshots.size() < setup.output_times.size() &&
           t >= setup.output_times[result.snapshots.size()] - 0.5 * dt)
      result.snapshots.emplace_back(t, u);
  };

  std::vector<double> crossings;
  double previous = u[setup.largest_component];
  record(true);
  while (integrator.steps() < steps)
  {
    integrator.step();
    // Zero crossings of the mode's largest component, interpolated linearly.
    const double current = u[setup.largest_component];
    if (setup.measure_period && (previous < 0.0) != (current < 0.0))
      crossings.push_back(integrator.time() - dt * current / (current - previous));
    previous = current;
    const double energy = total_energy();
    // A run that grows without bound is stopped, never written out as inf or NaN.
    if (!integrator.finite() || std::abs(energy - initial_energy) > 1e3 * energy_scale)
    {
      result.stable = false;
      break;
    }
    if (problem.symmetric)
      result.energy_drift =
          std::max(result.energy_drift, std::abs(energy - initial_energy) / energy_scale);
    record(integrator.steps() % stride == 0 || integrator.steps() == steps);
  }
  result.steps = integrator.steps();
  result.end_time = integrator.time();
  result.u_error_max = u_error.maximum();
  result.u_error_l2 = u_error.l2();
  result.v_error_max = v_error.maximum();
  result.v_error_l2 = v_error.l2();
  result.stress_error_max = stress_error.maximum();
  result.stress_error_l2 = stress_error.l2();
  const unsigned int s = setup.overshoot_station;
  if (s < n_stations && largest_exact_stress[s] > 0.0)
    result.stress_overshoot = largest_stress[s] / largest_exact_stress[s] - 1.0;
  // Consecutive crossings are half a period apart.
  if (crossings.size() >= 2)
    result.period_measured = 2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
  return result;
}

template TransientResult integrate(const TransientSetup<1>&, TimeScheme, double);
template TransientResult integrate(const TransientSetup<2>&, TimeScheme, double);
template TransientResult integrate(const TransientSetup<3>&, TimeScheme, double);
} // namespace sphfem

#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/solvers/time_integrator.h>
#include <sphfem/studies/plane_wave.h>

#include <deal.II/base/point.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

namespace sphfem
{
/// What one run (a configuration, a scheme, a time step) hands the study's files.
struct TransientResult
{
  unsigned int steps = 0;
  double end_time = 0.0;
  bool stable = true;
  double u_error_max = 0.0, u_error_l2 = 0.0;
  double v_error_max = 0.0, v_error_l2 = 0.0;
  double stress_error_max = 0.0, stress_error_l2 = 0.0;
  double stress_overshoot = std::nan("");
  double front_width = std::nan("");
  double energy_drift = 0.0;
  double period_measured = std::nan("");
  /// transient.csv's rows, station by station (gnuplot draws a line through consecutive rows
  /// only).
  struct Row
  {
    double t, x, u, v, u_exact, v_exact, x_stress, stress, stress_exact;
  };
  std::vector<std::vector<Row>> rows;
  /// The strain at every strain point at some instants: (t, values).
  std::vector<std::pair<double, dealii::Vector<double>>> field;
  /// The displacement at the unknowns at the output times: (t, values).
  std::vector<std::pair<double, dealii::Vector<double>>> snapshots;
};

/// What one run needs besides its scheme and time step.
template <int dim>
struct TransientSetup
{
  const DiscreteProblem<dim>* problem = nullptr;
  dealii::Vector<double> u0, v0;
  /// The constant load f; empty: none.
  dealii::Vector<double> load;
  /// What the load's boundary data add to problem->strain u; empty: nothing.
  dealii::Vector<double> strain_offset;
  /// By station: where its field is read (the station itself, or the nearest unknown of a
  /// method with point values), that field as pairs (unknown, weight), and the nearest strain
  /// point.
  std::vector<dealii::Point<dim>> station_points;
  std::vector<std::vector<std::pair<unsigned int, double>>> station_weights;
  std::vector<unsigned int> station_strain_point;

  /// The field `u` at station s.
  double at_station(const dealii::Vector<double>& u, const std::size_t s) const
  {
    double value = 0.0;
    for (const auto& [j, weight] : station_weights[s])
      value += weight * u[j];
    return value;
  }
  /// Where the stress overshoot is measured: the station nearest x = 0.
  unsigned int overshoot_station = 0;
  /// The exact u and v at a station and the exact strain at a strain point, NaN where unknown.
  std::function<WaveState(unsigned int station, double t)> exact_at_station;
  std::function<double(unsigned int point, double t)> exact_strain;
  /// The errors' units; the energy's, or 0 for the initial energy.
  double u_scale = 1.0, v_scale = 1.0, stress_scale = 1.0, energy_scale = 0.0;
  /// With 'Load' = mode: the component whose zero crossings give the measured period.
  bool measure_period = false;
  unsigned int largest_component = 0;
  /// The front's width is measured at front_time if it is finite.
  double front_time = std::nan("");
  double front_ahead = 0.0, front_behind = 1.0, spacing = 1.0;
  bool front_ahead_at_small_x = true;
  double end_time = 1.0;
  unsigned int rows_per_station = 400, field_rows = 0;
  /// Ascending.
  std::vector<double> output_times;
};

/// Integrates one run and measures it against the exact solution; a run whose energy leaves
/// its scale a thousandfold, or that is no longer finite, is stopped and reported unstable.
template <int dim>
TransientResult integrate(const TransientSetup<dim>& setup, TimeScheme scheme, double dt);

} // namespace sphfem

#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/domain.h>
#include <sphfem/studies/transient_run.h>

#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// The units the transient plots draw in: g L and g (step), v0 L and v0 (impact), else 1; the
/// axis labels and ranges that go with them (empty: gnuplot's own).
struct TransientPlotUnits
{
  double displacement = 1.0, stress = 1.0;
  std::string displacement_label, stress_label, stress_name;
  std::string displacement_range, stress_range;
};

enum class LoadKind
{
  step_stress,
  impact,
  mode,
  initial_value
};

/// What sets a transient run going and what it is measured against (formulas section 10):
/// the end x = L pulled by a step stress or the body striking a rigid wall (both the plane
/// wave along x of d'Alembert's solution), one of the configuration's own discrete modes
/// released from rest, or initial values given as expressions.
template <int dim>
class TransientLoad
{
public:
  /// 'Load' and the entries of each kind, in the transient study's subsection.
  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm);

  /// Throws InputError naming the entry: a plane wave on a body that does not carry one, an
  /// expression that does not parse.
  void check(const Domain<dim>& domain) const;

  LoadKind kind() const { return load; }
  /// A load whose exact solution is the plane wave of FixedFreeBar.
  bool plane_wave() const { return load == LoadKind::step_stress || load == LoadKind::impact; }
  /// Whether the runs have an exact solution to be measured against.
  bool has_exact_solution() const;

  /// The load in words, for titles.
  std::string description() const;
  /// What the errors are measured against, in words.
  std::string reference_description() const;

  /// The units the plots draw in, for a body of length `length` along x.
  TransientPlotUnits plot_units(double length) const;

  /// Sets the initial values, the forcing, the exact solution at the stations and the scales
  /// of `setup`, whose stations are placed, for `problem`; the stations record `component`.
  /// With 'Load' = mode, `omega_h` receives the mode's omega_h, NaN if its eigenvalue is not
  /// real and positive (then there is no standing wave to release); throws InputError for a
  /// mode out of reach. With initial values, `measure_period` asks for the period of u at the
  /// first station.
  void apply(const DiscreteProblem<dim>& problem,
             const Domain<dim>& domain,
             unsigned int component,
             bool measure_period,
             TransientSetup<dim>& setup,
             double& omega_h) const;

private:
  void apply_plane_wave(const DiscreteProblem<dim>& problem,
                        const Domain<dim>& domain,
                        TransientSetup<dim>& setup) const;
  void apply_mode(const DiscreteProblem<dim>& problem,
                  TransientSetup<dim>& setup,
                  double& omega_h) const;
  void apply_initial_values(const DiscreteProblem<dim>& problem,
                            const Domain<dim>& domain,
                            unsigned int component,
                            bool measure_period,
                            TransientSetup<dim>& setup) const;

  LoadKind load = LoadKind::step_stress;
  unsigned int mode = 1;
  double end_strain = 0.01;
  double impact_velocity = 0.01;
  std::string initial_displacement = "0";
  std::string initial_velocity = "0";
  std::string exact_displacement;
};
} // namespace sphfem

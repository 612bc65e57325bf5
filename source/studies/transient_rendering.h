#pragma once

#include "transient_load.h"

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/result_file.h>
#include <sphfem/output/gnuplot_script.h>

#include <deal.II/lac/vector.h>

#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// The transient study's two histories against time, in the load's units: the displacement
/// at the first station (transient-end) and the stress at `stress_station` (transient-stress),
/// one curve per run over the exact one.
class TransientHistoryPlots
{
public:
  /// `exact_displacement` and `exact_stress`: whether the first run's exact curves are drawn.
  TransientHistoryPlots(const TransientPlotUnits& units,
                        const std::string& load_description,
                        double end_time,
                        unsigned int stress_station,
                        bool exact_displacement,
                        bool exact_stress);

  /// The curves of run `run_number` of transient.csv, titled `title`.
  void add_run(unsigned int run_number, const std::string& title);

  const GnuplotScript& end() const { return end_plot; }
  const GnuplotScript& stress() const { return stress_plot; }

private:
  TransientPlotUnits units;
  unsigned int stress_station;
  bool exact_displacement, exact_stress;
  GnuplotScript end_plot, stress_plot;
};

/// The x-t diagrams of transient-field.csv, one pm3d map per run (block `index` k - 1 for run
/// k, titled `titles`[k - 1]): the stress over `unit` (named `unit_name`), on a diverging
/// palette, from -2.5 to 2.5 units if `fixed_range`.
std::string xt_script(const std::vector<std::string>& titles,
                      double unit,
                      const std::string& unit_name,
                      bool fixed_range,
                      double length,
                      double end_time);

/// Run `run_number`'s displacement at its output times: transient-<run>-<k>.vtu, their series
/// transient-<run>.pvd for ParaView and the contact sheet transient-snapshots-<run> (the
/// deformed body for a vector field, else colours), each in units of the largest displacement
/// after the start (`fallback_scale` if there is none), titled by `label` and `title`.
/// Appends the files to `files`; returns the sheet's name.
template <int dim>
std::string
render_snapshots(const DiscreteProblem<dim>& problem,
                 const std::vector<std::pair<double, dealii::Vector<double>>>& snapshots,
                 double fallback_scale,
                 unsigned int run_number,
                 const std::string& label,
                 const std::string& title,
                 bool stable,
                 std::vector<ResultFile>& files);
} // namespace sphfem

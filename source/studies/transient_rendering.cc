#include "transient_rendering.h"

#include <sphfem/core/field_output.h>
#include <sphfem/core/number_text.h>
#include <sphfem/studies/mode_shape_output.h>

#include <deal.II/base/data_out_base.h>

#include <algorithm>
#include <sstream>

namespace sphfem
{
namespace
{
GnuplotScript history_plot(const std::string& name,
                           const std::string& title,
                           const std::string& load_description,
                           const double end_time,
                           const std::string& ylabel,
                           const std::string& yrange)
{
  GnuplotScript plot(name, title + " against time, " + load_description);
  plot.set("set xlabel \"t c / L\"")
      .set("set xrange [0:" + printed(end_time) + "]")
      .set("set ylabel \"" + ylabel + "\"");
  if (!yrange.empty())
    plot.set("set yrange " + yrange);
  return plot;
}
} // namespace

TransientHistoryPlots::TransientHistoryPlots(const TransientPlotUnits& units,
                                             const std::string& load_description,
                                             const double end_time,
                                             const unsigned int stress_station,
                                             const bool exact_displacement,
                                             const bool exact_stress)
  : units(units)
  , stress_station(stress_station)
  , exact_displacement(exact_displacement)
  , exact_stress(exact_stress)
  , end_plot(history_plot("transient-end",
                          "Displacement at the first station",
                          load_description,
                          end_time,
                          units.displacement_label,
                          units.displacement_range))
  , stress_plot(history_plot("transient-stress",
                             "Stress at station " + std::to_string(stress_station),
                             load_description,
                             end_time,
                             units.stress_label,
                             units.stress_range))
{
}

void TransientHistoryPlots::add_run(const unsigned int run_number, const std::string& title)
{
  const std::string run_rows = "column(\"run\") == " + std::to_string(run_number);
  const std::string at_end = run_rows + " && column(\"station\") == 1";
  const std::string at_stress =
      run_rows + " && column(\"station\") == " + std::to_string(stress_station);
  const std::string u_unit = printed(units.displacement), stress_unit = printed(units.stress);
  if (run_number == 1)
  {
    if (exact_displacement)
      end_plot.curve("transient.csv",
                     "\"t\":(" + at_end + " ? column(\"u_exact\") / " + u_unit + " : 1/0)",
                     "with lines lw 3 lc rgb \"#bbbbbb\"", "exact");
    if (exact_stress)
      stress_plot.curve("transient.csv",
                        "\"t\":(" + at_stress + " ? column(\"stress_exact\") / " + stress_unit +
                            " : 1/0)",
                        "with lines lw 3 lc rgb \"#bbbbbb\"", "exact");
  }
  end_plot.curve("transient.csv", "\"t\":(" + at_end + " ? column(\"u\") / " + u_unit + " : 1/0)",
                 "with lines", title);
  stress_plot.curve("transient.csv",
                    "\"t\":(" + at_stress + " ? column(\"stress\") / " + stress_unit + " : 1/0)",
                    "with lines", title);
}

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
          << "splot 'transient-field.csv' index " << k << " using 2:1:($3 / " << unit
          << ") with pm3d\n";
    out << "unset multiplot\n";
  };
  draw("set terminal svg size " + size + " dynamic noenhanced font \"sans,10\"", "svg");
  draw("set terminal pngcairo size " + size + " noenhanced font \"sans,9\"", "png");
  return out.str();
}

template <int dim>
std::string
render_snapshots(const DiscreteProblem<dim>& problem,
                 const std::vector<std::pair<double, dealii::Vector<double>>>& snapshots,
                 const double fallback_scale,
                 const unsigned int run_number,
                 const std::string& label,
                 const std::string& title,
                 const bool stable,
                 std::vector<ResultFile>& files)
{
  std::vector<std::pair<double, std::string>> series;
  std::vector<Field> panels;
  std::vector<double> values(problem.size());
  // Colours in units of the largest displacement after the start: a spreading pulse stays
  // visible.
  double scale = 0.0;
  for (const auto& [t, u] : snapshots)
    if (t > 0.0)
      scale = std::max(scale, u.linfty_norm());
  if (!(scale > 0.0))
    scale = fallback_scale;
  for (std::size_t k = 0; k < snapshots.size(); ++k)
  {
    const auto& [t, u] = snapshots[k];
    const std::string name =
        "transient-" + std::to_string(run_number) + "-" + std::to_string(k + 1);
    for (unsigned int i = 0; i < values.size(); ++i)
      values[i] = u[i] / scale;
    for (auto& file :
         problem.field_output->vtu(name, {{"u", std::vector<double>(u.begin(), u.end())}}))
      files.push_back(std::move(file));
    series.emplace_back(t, name + ".vtu");
    panels.push_back({"t" + std::to_string(k + 1), values, label + ", t = " + printed(t)});
  }
  std::ostringstream pvd;
  dealii::DataOutBase::write_pvd_record(pvd, series);
  files.push_back({"transient-" + std::to_string(run_number) + ".pvd", pvd.str()});
  const std::string sheet = "transient-snapshots-" + std::to_string(run_number);
  std::vector<ResultFile> sheet_files;
  if constexpr (dim > 1)
    if (problem.n_components > 1)
      sheet_files = deformed_sheet(sheet, title + (stable ? "" : ", stopped: unstable"),
                                   problem.coordinates, problem.components, panels);
  if (sheet_files.empty())
    sheet_files = contact_sheet(sheet,
                                title + ": u / " + printed(scale) + " (colours clipped at 1)" +
                                    (stable ? "" : ", stopped: unstable"),
                                problem.coordinates, panels);
  for (auto& file : sheet_files)
    files.push_back(std::move(file));
  return sheet;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template std::string render_snapshots(                                                           \
      const DiscreteProblem<dim>&, const std::vector<std::pair<double, dealii::Vector<double>>>&,  \
      double, unsigned int, const std::string&, const std::string&, bool,                          \
      std::vector<ResultFile>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

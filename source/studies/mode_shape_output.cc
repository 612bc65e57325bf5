#include <sphfem/output/csv_table.h>
#include <sphfem/studies/mode_shape_output.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sphfem
{
namespace
{
/// The points drawn: every point, or every k-th for large sets; in 3D those in the layer of
/// points nearest the mid-plane in z.
template <int dim>
std::vector<unsigned int> drawn_points(const std::vector<dealii::Point<dim>>& points)
{
  std::vector<unsigned int> drawn;
  if (dim == 3 && !points.empty())
  {
    double low = points[0][dim - 1], high = low;
    for (const auto& point : points)
    {
      low = std::min(low, point[dim - 1]);
      high = std::max(high, point[dim - 1]);
    }
    const double middle = 0.5 * (low + high);
    double nearest = points[0][dim - 1];
    for (const auto& point : points)
      if (std::abs(point[dim - 1] - middle) < std::abs(nearest - middle))
        nearest = point[dim - 1];
    const double layer = 0.25 * (high - low) / std::cbrt(double(points.size()));
    for (unsigned int i = 0; i < points.size(); ++i)
      if (std::abs(points[i][dim - 1] - nearest) <= layer)
        drawn.push_back(i);
  }
  else
    for (unsigned int i = 0; i < points.size(); ++i)
      drawn.push_back(i);
  const std::size_t most = 40000;
  if (drawn.size() > most)
  {
    const std::size_t stride = (drawn.size() + most - 1) / most;
    std::vector<unsigned int> thinned;
    for (std::size_t k = 0; k < drawn.size(); k += stride)
      thinned.push_back(drawn[k]);
    drawn = std::move(thinned);
  }
  return drawn;
}
} // namespace

template <int dim>
std::vector<ResultFile> contact_sheet(const std::string& name,
                                      const std::string& title,
                                      const std::vector<dealii::Point<dim>>& points,
                                      const std::vector<Field>& fields)
{
  const char* const axes[] = {"x", "y", "z"};
  std::vector<std::string> columns(axes, axes + dim);
  for (const Field& field : fields)
    columns.push_back(field.name);
  CsvTable table(columns);
  const std::vector<unsigned int> drawn = drawn_points(points);
  for (const unsigned int i : drawn)
  {
    table.new_row();
    for (unsigned int d = 0; d < dim; ++d)
      table.add(points[i][d]);
    for (const Field& field : fields)
      table.add(field.values[i]);
  }

  const unsigned int panel_width = 320, panel_height = dim == 1 ? 220 : 300;
  // Square markers about as wide as the spacing of the points, so that they tile the panel.
  const double marker =
      std::clamp(55.0 / std::sqrt(double(std::max<std::size_t>(drawn.size(), 1))), 0.15, 4.0);

  std::ostringstream script;
  script << "# Written by sphfem; restyle freely, then run: gnuplot " << name << ".gp\n"
         << "set datafile separator comma\n";
  if (dim > 1)
  {
    // The frame half a spacing outside the points, so that the markers of the boundary
    // points lie inside it.
    double low[2] = {0.0, 0.0}, high[2] = {0.0, 0.0};
    for (unsigned int d = 0; d < 2; ++d)
      if (!drawn.empty())
      {
        low[d] = high[d] = points[drawn[0]][d];
        for (const unsigned int i : drawn)
        {
          low[d] = std::min(low[d], points[i][d]);
          high[d] = std::max(high[d], points[i][d]);
        }
      }
    const double margin = 0.5 * std::max(high[0] - low[0], high[1] - low[1]) /
                          std::max(1.0, std::sqrt(double(drawn.size())) - 1.0);
    script << "set size ratio -1\n"
           << "set xrange [" << low[0] - margin << ":" << high[0] + margin << "]\n"
           << "set yrange [" << low[1] - margin << ":" << high[1] + margin << "]\n"
           << "set palette defined (-1 \"#2166ac\", 0 \"#f7f7f7\", 1 \"#b2182b\")\n"
           << "set cbrange [-1:1]\nunset colorbox\nunset key\nunset tics\n";
  }
  else
    script << "set grid\nunset key\nset yrange [-1.1:1.1]\n";
  std::vector<std::pair<std::string, std::string>> panels;
  for (const Field& field : fields)
  {
    std::ostringstream plot;
    if (dim == 1)
      plot << "plot '" << name << ".csv' using \"x\":\"" << field.name
           << "\" with lines linewidth 2\n";
    else
      plot << "plot '" << name << ".csv' using \"x\":\"y\":\"" << field.name
           << "\" with points pointtype 5 pointsize " << marker << " palette\n";
    panels.emplace_back(field.caption.empty() ? field.name : field.caption, plot.str());
  }
  script << sheet_panels(name, title, panels, panel_width, panel_height);
  return {{name + ".csv", table.str()}, {name + ".gp", script.str()}};
}

std::string sheet_panels(const std::string& name,
                         const std::string& title,
                         const std::vector<std::pair<std::string, std::string>>& panels,
                         const unsigned int panel_width,
                         const unsigned int panel_height)
{
  const unsigned int n_panels = std::max<std::size_t>(panels.size(), 1);
  const unsigned int n_columns = std::min(3u, n_panels);
  const unsigned int n_rows = (n_panels + n_columns - 1) / n_columns;
  std::ostringstream out;
  const auto draw = [&](const std::string& terminal) {
    out << "\n"
        << terminal << "\nset output '" << name
        << (terminal.find("svg") != std::string::npos ? ".svg" : ".png") << "'\n"
        << "set multiplot layout " << n_rows << "," << n_columns << " title \"" << title
        << "\" noenhanced\n";
    for (const auto& [panel_title, plot] : panels)
      out << "set title \"" << panel_title << "\" noenhanced\n" << plot;
    out << "unset multiplot\n";
  };
  const std::string size =
      std::to_string(n_columns * panel_width) + "," + std::to_string(n_rows * panel_height + 40);
  draw("set terminal svg size " + size + " dynamic noenhanced font \"sans,10\"");
  draw("set terminal pngcairo size " + size + " noenhanced font \"sans,9\"");
  return out.str();
}

template std::vector<ResultFile> contact_sheet(const std::string&,
                                               const std::string&,
                                               const std::vector<dealii::Point<1>>&,
                                               const std::vector<Field>&);
template std::vector<ResultFile> contact_sheet(const std::string&,
                                               const std::string&,
                                               const std::vector<dealii::Point<2>>&,
                                               const std::vector<Field>&);
template std::vector<ResultFile> contact_sheet(const std::string&,
                                               const std::string&,
                                               const std::vector<dealii::Point<3>>&,
                                               const std::vector<Field>&);
} // namespace sphfem

#include <sphfem/studies/mode_shape_output.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace sphfem
{
namespace
{
/// The distinct values of `values` to 1e-9 of their spread, increasing.
std::vector<double> distinct(std::vector<double> values)
{
  std::sort(values.begin(), values.end());
  const double spread = values.empty() ? 0.0 : values.back() - values.front();
  std::vector<double> result;
  for (const double value : values)
    if (result.empty() || value - result.back() > 1e-9 * spread)
      result.push_back(value);
  return result;
}

std::size_t position_in(const std::vector<double>& sorted, const double value)
{
  const auto at = std::lower_bound(sorted.begin(), sorted.end(), value - 1e-9);
  return std::min<std::size_t>(at - sorted.begin(), sorted.size() - 1);
}
} // namespace

template <int dim>
std::vector<ResultFile> deformed_sheet(const std::string& name,
                                       const std::string& title,
                                       const std::vector<dealii::Point<dim>>& points,
                                       const std::vector<unsigned int>& components,
                                       const std::vector<Field>& fields)
{
  static_assert(dim > 1, "a 1D displacement is drawn as a curve by contact_sheet");
  // The points of the unknowns, each once, with the displacement of every field there.
  std::map<std::array<long long, dim>, unsigned int> index_of;
  std::vector<dealii::Point<dim>> nodes;
  double extent = 0.0;
  for (const auto& p : points)
    for (unsigned int d = 0; d < dim; ++d)
      extent = std::max(extent, std::abs(p[d]));
  std::vector<unsigned int> node_of(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    std::array<long long, dim> key;
    for (unsigned int d = 0; d < dim; ++d)
      key[d] = std::llround(points[i][d] / (extent + 1e-300) * 1e9);
    const auto [found, inserted] = index_of.emplace(key, nodes.size());
    if (inserted)
      nodes.push_back(points[i]);
    node_of[i] = found->second;
  }
  std::vector<std::vector<dealii::Tensor<1, dim>>> displacement(
      fields.size(), std::vector<dealii::Tensor<1, dim>>(nodes.size()));
  for (std::size_t f = 0; f < fields.size(); ++f)
    for (std::size_t i = 0; i < points.size(); ++i)
      displacement[f][node_of[i]][components[i]] = fields[f].values[i];

  // In 3D the layer of nodes nearest the mid-plane in z, drawn in its plane.
  std::vector<unsigned int> drawn;
  if (dim == 3)
  {
    std::vector<double> z;
    for (const auto& node : nodes)
      z.push_back(node[dim - 1]);
    const auto levels = distinct(z);
    const double middle = 0.5 * (levels.front() + levels.back());
    double nearest = levels.front();
    for (const double level : levels)
      if (std::abs(level - middle) < std::abs(nearest - middle))
        nearest = level;
    for (unsigned int k = 0; k < nodes.size(); ++k)
      if (std::abs(nodes[k][dim - 1] - nearest) <= 1e-9 * (levels.back() - levels.front()))
        drawn.push_back(k);
  }
  else
    for (unsigned int k = 0; k < nodes.size(); ++k)
      drawn.push_back(k);

  // Each field scaled so that its largest in-plane displacement is a tenth of the body.
  std::vector<double> x, y;
  for (const unsigned int k : drawn)
  {
    x.push_back(nodes[k][0]);
    y.push_back(nodes[k][1]);
  }
  const auto xs = distinct(x), ys = distinct(y);
  const double size = std::max(xs.back() - xs.front(), ys.back() - ys.front());
  std::vector<double> scale(fields.size(), 0.0);
  for (std::size_t f = 0; f < fields.size(); ++f)
  {
    double largest = 0.0;
    for (const unsigned int k : drawn)
      largest = std::max(largest, std::hypot(displacement[f][k][0], displacement[f][k][1]));
    scale[f] = largest > 0.0 ? 0.1 * size / largest : 0.0;
  }

  // A tensor grid of nodes is drawn as its grid lines, deformed, its missing nodes (those of
  // fixed faces) at rest where they lie on the frame; any other set as points. The rows:
  // undeformed x, y, then each field's deformed x, y.
  std::vector<int> at_grid(xs.size() * ys.size(), -1);
  for (const unsigned int k : drawn)
    at_grid[position_in(ys, nodes[k][1]) * xs.size() + position_in(xs, nodes[k][0])] = k;
  bool grid = xs.size() > 1 && ys.size() > 1;
  for (std::size_t j = 0; j < ys.size() && grid; ++j)
    for (std::size_t i = 0; i < xs.size() && grid; ++i)
      if (at_grid[j * xs.size() + i] < 0)
      {
        grid = i == 0 || j == 0 || i + 1 == xs.size() || j + 1 == ys.size();
        dealii::Point<dim> rest;
        rest[0] = xs[i];
        rest[1] = ys[j];
        if (dim == 3 && !drawn.empty())
          rest[dim - 1] = nodes[drawn[0]][dim - 1];
        at_grid[j * xs.size() + i] = nodes.size();
        nodes.push_back(rest);
        for (auto& field : displacement)
          field.emplace_back();
      }
  std::ostringstream data;
  data << std::setprecision(8) << "# x, y, then for each field its deformed x and y:";
  for (const Field& field : fields)
    data << " " << field.name;
  data << "\n";
  const auto row = [&](const unsigned int k) {
    data << nodes[k][0] << "," << nodes[k][1];
    for (std::size_t f = 0; f < fields.size(); ++f)
      data << "," << nodes[k][0] + scale[f] * displacement[f][k][0] << ","
           << nodes[k][1] + scale[f] * displacement[f][k][1];
    data << "\n";
  };
  if (grid)
  {
    // Block 0: lines of constant y; block 1: lines of constant x; at most about 24 of each
    // (every node along a line drawn), the frame's always.
    const auto kept = [](const std::size_t index, const std::size_t count) {
      const std::size_t stride = (count + 23) / 24;
      return index % stride == 0 || index + 1 == count;
    };
    for (std::size_t j = 0; j < ys.size(); ++j)
      if (kept(j, ys.size()))
      {
        for (std::size_t i = 0; i < xs.size(); ++i)
          row(at_grid[j * xs.size() + i]);
        data << "\n";
      }
    data << "\n";
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (kept(i, xs.size()))
      {
        for (std::size_t j = 0; j < ys.size(); ++j)
          row(at_grid[j * xs.size() + i]);
        data << "\n";
      }
  }
  else
    for (const unsigned int k : drawn)
      row(k);

  const double margin = 0.15 * size;
  const double aspect =
      (ys.back() - ys.front() + 2 * margin) / (xs.back() - xs.front() + 2 * margin);
  const unsigned int panel_width = 320,
                     panel_height =
                         std::clamp<unsigned int>(std::lround(320 * aspect) + 40, 110, 340);
  std::ostringstream script;
  script << "# Written by sphfem; restyle freely, then run: gnuplot " << name << ".gp\n"
         << "# Each panel: the undeformed " << (grid ? "grid" : "points") << " in grey, the "
         << "mode deformed, its largest displacement a tenth of the body.\n"
         << "set datafile separator comma\n"
         << "set size ratio -1\n"
         << "set xrange [" << xs.front() - margin << ":" << xs.back() + margin << "]\n"
         << "set yrange [" << ys.front() - margin << ":" << ys.back() + margin << "]\n"
         << "unset key\nunset tics\nunset border\n";
  std::vector<std::pair<std::string, std::string>> panels;
  for (std::size_t f = 0; f < fields.size(); ++f)
  {
    const std::string columns = std::to_string(3 + 2 * f) + ":" + std::to_string(4 + 2 * f);
    std::ostringstream plot;
    if (grid)
      plot << "plot '" << name << ".csv' using 1:2 with lines linecolor rgb \"#c8c8c8\", "
           << "'' using " << columns << " with lines linewidth 1 linecolor rgb \"#b2182b\"\n";
    else
      plot << "plot '" << name << ".csv' using 1:2 with points pointtype 7 pointsize 0.3 "
           << "linecolor rgb \"#c8c8c8\", '' using " << columns
           << " with points pointtype 7 pointsize 0.35 linecolor rgb \"#b2182b\"\n";
    panels.emplace_back(fields[f].caption.empty() ? fields[f].name : fields[f].caption, plot.str());
  }
  script << sheet_panels(name, title, panels, panel_width, panel_height);
  return {{name + ".csv", data.str()}, {name + ".gp", script.str()}};
}

template std::vector<ResultFile> deformed_sheet(const std::string&,
                                                const std::string&,
                                                const std::vector<dealii::Point<2>>&,
                                                const std::vector<unsigned int>&,
                                                const std::vector<Field>&);
template std::vector<ResultFile> deformed_sheet(const std::string&,
                                                const std::string&,
                                                const std::vector<dealii::Point<3>>&,
                                                const std::vector<unsigned int>&,
                                                const std::vector<Field>&);
} // namespace sphfem

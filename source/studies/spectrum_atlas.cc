#include <sphfem/output/csv_table.h>
#include <sphfem/studies/spectrum_atlas.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace sphfem
{
namespace
{
/// One panel: a base label with values of its swept entries after the first; rows are the
/// values of the first.
struct AtlasPanel
{
  std::string title;
  std::string row_entry;
  std::vector<std::string> rows;
  /// (row, digest) of the configurations drawn.
  std::vector<std::pair<int, const SpectrumDigest*>> members;
  /// The panel's rows of spectrum-atlas.csv, [first, last) from 0: its modes, then its counts
  /// (gnuplot reads only those, see GnuplotScript::curve_of_rows).
  std::size_t modes_begin = 0, modes_end = 0, counts_end = 0;
  /// Every row holds a configuration with the same number of modes: the modes are written as
  /// a complete grid (a NaN value for a mode not drawn), which gnuplot draws as one image
  /// rather than a box per mode.
  bool grid = false;
};

/// The position of `item` in `items`, appended if it is not there yet (panels and rows in
/// order of first appearance).
template <typename T>
std::size_t position_in(std::vector<T>& items, const T& item)
{
  const auto found = std::find(items.begin(), items.end(), item);
  if (found != items.end())
    return found - items.begin();
  items.push_back(item);
  return items.size() - 1;
}

std::vector<AtlasPanel> panels_of(const std::vector<SpectrumDigest>& digests,
                                  const std::string& baseline_label)
{
  std::vector<std::string> keys;
  std::vector<AtlasPanel> panels;
  for (const SpectrumDigest& digest : digests)
  {
    if (digest.swept.empty() || digest.base_label == baseline_label)
      continue;
    // "label: kernel=wendland-c2, N=41", the label's names of the entries after the first.
    const auto open = digest.label.find('[');
    std::vector<std::string> parts;
    for (std::size_t begin = open + 1, end = digest.label.find(';', begin);;
         begin = end + 1, end = digest.label.find(';', begin))
    {
      parts.push_back(digest.label.substr(
          begin, (end == std::string::npos ? digest.label.size() - 1 : end) - begin));
      if (end == std::string::npos)
        break;
    }
    std::string title = digest.base_label;
    for (std::size_t e = 1; e < parts.size(); ++e)
      title += (e == 1 ? ": " : ", ") + parts[e];
    const std::size_t p = position_in(keys, title);
    if (p == panels.size())
      panels.push_back({title, digest.swept[0].first, {}, {}});
    const int row = position_in(panels[p].rows, digest.swept[0].second);
    panels[p].members.emplace_back(row, &digest);
  }
  // The baseline with each panel's number of modes, as row -1.
  for (AtlasPanel& panel : panels)
  {
    const unsigned int N = panel.members.front().second->spectrum.total_modes;
    const bool one_size = std::all_of(panel.members.begin(), panel.members.end(),
                                      [&](auto& m) { return m.second->spectrum.total_modes == N; });
    for (const SpectrumDigest& digest : digests)
      if (one_size && !baseline_label.empty() && digest.base_label == baseline_label &&
          digest.spectrum.total_modes == N)
      {
        panel.members.emplace_back(-1, &digest);
        break;
      }
    // The grid's rows in order from the bottom: the baseline, then the swept values.
    std::sort(panel.members.begin(), panel.members.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t swept_rows = 0;
    for (const auto& member : panel.members)
      swept_rows += member.first >= 0;
    panel.grid = one_size && swept_rows == panel.rows.size();
  }
  return panels;
}

/// The count quantities of the second map, with their tic labels.
std::vector<std::pair<std::string, std::string>> count_quantities(const bool matched)
{
  std::vector<std::pair<std::string, std::string>> quantities = {
      {"complex", "complex"}, {"negative_real", "Re < 0"}, {"near_zero", "near-zero"}};
  if (matched)
    quantities.emplace_back("spurious", "spurious");
  return quantities;
}

unsigned int count_of(const SpectrumDigest& digest, const std::string& quantity)
{
  if (quantity == "complex")
    return digest.counts.complex;
  if (quantity == "negative_real")
    return digest.counts.negative_real;
  if (quantity == "near_zero")
    return digest.counts.near_zero;
  return digest.spectrum.n_spurious();
}

std::string quoted(const std::string& text)
{
  std::string escaped;
  for (const char c : text)
    escaped += c == '"' ? std::string("\\\"") : std::string(1, c);
  return "\"" + escaped + "\"";
}

/// A multiplot script drawing `panel_plot(p)` for every panel, as SVG and PNG.
template <typename PanelPlot>
std::string multiplot(const std::string& name,
                      const std::string& title,
                      const std::string& preamble,
                      const std::vector<AtlasPanel>& panels,
                      const std::size_t n_columns,
                      PanelPlot&& panel_plot)
{
  const std::size_t n_layout_rows = (panels.size() + n_columns - 1) / n_columns;
  std::size_t most_rows = 0;
  for (const AtlasPanel& panel : panels)
    most_rows = std::max(most_rows, panel.rows.size() + 1);
  const std::string size = std::to_string(n_columns * 380 + 140) + "," +
                           std::to_string(n_layout_rows * (110 + 26 * most_rows) + 40);
  std::ostringstream out;
  out << "# Written by sphfem; restyle freely, then run: gnuplot " << name << ".gp\n"
      << "set datafile separator comma\nunset key\n"
      << preamble;
  for (const auto& [terminal, extension] :
       {std::pair<std::string, std::string>{
            "set terminal svg size " + size + " dynamic noenhanced font \"sans,10\"", "svg"},
        {"set terminal pngcairo size " + size + " noenhanced font \"sans,9\"", "png"}})
  {
    out << "\n"
        << terminal << "\nset output '" << name << "." << extension << "'\n"
        << "set multiplot layout " << n_layout_rows << "," << n_columns << " title "
        << quoted(title) << " noenhanced\n";
    // One colour box per row of panels, at its end.
    for (std::size_t p = 0; p < panels.size(); ++p)
      out << (p % n_columns == n_columns - 1 || p + 1 == panels.size() ? "set colorbox\n"
                                                                       : "unset colorbox\n")
          << panel_plot(p);
    out << "unset multiplot\n";
  }
  return out.str();
}

/// ytics, yrange, the title and the line above the baseline row of panel `p`.
std::string panel_frame(const AtlasPanel& panel, const double x_left, const double x_right)
{
  std::ostringstream out;
  const bool with_baseline =
      std::any_of(panel.members.begin(), panel.members.end(), [](auto& m) { return m.first < 0; });
  out << "set title " << quoted(panel.title) << " noenhanced\nset ytics (";
  for (std::size_t r = 0; r < panel.rows.size(); ++r)
    out << (r ? ", " : "") << quoted(panel.rows[r]) << " " << r;
  for (const auto& [row, digest] : panel.members)
    if (row < 0)
      out << ", " << quoted(digest->label) << " -1";
  out << ")\nset ylabel " << quoted(panel.row_entry) << "\nset yrange ["
      << (with_baseline ? -1.5 : -0.5) << ":" << panel.rows.size() - 0.5 << "]\nunset arrow\n";
  if (with_baseline)
    out << "set arrow from " << x_left << ",-0.5 to " << x_right
        << ",-0.5 nohead front linewidth 2 linecolor rgb \"black\"\n";
  return out.str();
}
} // namespace

std::vector<ResultFile> spectrum_atlas(const std::vector<SpectrumDigest>& digests,
                                       const std::string& baseline_label,
                                       const bool matched)
{
  std::vector<AtlasPanel> panels = panels_of(digests, baseline_label);
  if (panels.empty())
    return {};
  const auto quantities = count_quantities(matched);

  CsvTable table({"method", "panel", "row", "quantity", "x", "half_width", "value", "count"});
  std::size_t n_rows = 0;
  for (std::size_t p = 0; p < panels.size(); ++p)
  {
    panels[p].modes_begin = n_rows;
    for (const auto& [row, digest] : panels[p].members)
    {
      const unsigned int N = digest->spectrum.total_modes;
      // omega_h / omega by mode number, NaN for a mode not computed or spurious.
      std::vector<double> ratios(N, std::numeric_limits<double>::quiet_NaN());
      for (const SpectrumMode& mode : digest->spectrum.modes)
        if (!mode.spurious && mode.n >= 1 && mode.n <= N)
          ratios[mode.n - 1] = mode.omega_ratio;
      for (unsigned int n = 1; n <= N; ++n)
        if (panels[p].grid || !std::isnan(ratios[n - 1]))
        {
          table.new_row()
              .add(digest->label)
              .add(static_cast<unsigned int>(p))
              .add(std::to_string(row))
              .add(std::string("omega_ratio"))
              .add(double(n) / N)
              .add(0.5 / N)
              .add(ratios[n - 1])
              .add(std::string());
          ++n_rows;
        }
    }
    panels[p].modes_end = n_rows;
    for (const auto& [row, digest] : panels[p].members)
      for (std::size_t q = 0; q < quantities.size(); ++q)
      {
        const unsigned int count = count_of(*digest, quantities[q].first);
        table.new_row()
            .add(digest->label)
            .add(static_cast<unsigned int>(p))
            .add(std::to_string(row))
            .add(quantities[q].first)
            .add(static_cast<unsigned int>(q))
            .add(0.5)
            .add(double(count) / digest->spectrum.total_modes)
            .add(count);
        ++n_rows;
      }
    panels[p].counts_end = n_rows;
  }

  // As many panels across as the last swept entry has values, when there are several.
  std::vector<std::string> last_values;
  for (const auto& [row, digest] : panels.front().members)
    if (row >= 0 && digest->swept.size() > 1)
      position_in(last_values, digest->swept.back().second);
  std::size_t n_columns = last_values.size();
  for (const AtlasPanel& panel : panels)
    if (panel.members.front().second->base_label !=
        panels.front().members.front().second->base_label)
      n_columns = 0;
  if (n_columns < 2 || n_columns > 6)
    n_columns = std::min<std::size_t>(panels.size(), 3);

  const std::string ratios =
      "set palette defined (0.5 \"#053061\", 0.8 \"#4393c3\", 0.95 \"#d1e5f0\", 0.99 "
      "\"#ffffff\", 1.01 \"#ffffff\", 1.05 \"#fddbc7\", 1.2 \"#d6604d\", 1.5 \"#67001f\")\n"
      "set cbrange [0.5:1.5]\nset cblabel \"omega_h / omega (white: within 1%)\"\n"
      "set xrange [0:1]\nset xlabel \"n / N\"\n";
  const std::string atlas = multiplot(
      "spectrum-atlas", "omega_h / omega of every swept configuration", ratios, panels, n_columns,
      [&](const std::size_t p) {
        const AtlasPanel& panel = panels[p];
        return panel_frame(panel, 0.0, 1.0) +
               (panel.modes_end == panel.modes_begin
                    ? std::string("plot NaN\n")
                    : "plot 'spectrum-atlas.csv' every ::" + std::to_string(panel.modes_begin) +
                          "::" + std::to_string(panel.modes_end - 1) +
                          (panel.grid ? " using \"x\":\"row\":\"value\" with image\n"
                                      : " using \"x\":\"row\":(1.5 * column(\"half_width\")):"
                                        "(0.42):\"value\" with boxxyerror fill solid 1.0 "
                                        "noborder fillcolor palette\n"));
      });

  std::ostringstream xtics;
  xtics << "set xtics (";
  for (std::size_t q = 0; q < quantities.size(); ++q)
    xtics << (q ? ", " : "") << quoted(quantities[q].second) << " " << q;
  xtics << ")\n";
  const double x_right = quantities.size() - 0.5;
  const std::string counts_preamble =
      "set palette defined (0 \"#ffffff\", 0.02 \"#fddbc7\", 0.2 \"#ef8a62\", 0.5 \"#b2182b\")\n"
      "set cbrange [0:0.5]\nset cblabel \"modes / N\"\nset xrange [-0.5:" +
      std::to_string(x_right) + "]\nunset xlabel\n" + xtics.str();
  const std::string counts = multiplot(
      "spectrum-atlas-counts",
      "Complex, negative-real, near-zero" + std::string(matched ? " and spurious" : "") +
          " modes of every swept configuration",
      counts_preamble, panels, n_columns, [&](const std::size_t p) {
        const std::string rows =
            "'spectrum-atlas.csv' every ::" + std::to_string(panels[p].modes_end) +
            "::" + std::to_string(panels[p].counts_end - 1);
        return panel_frame(panels[p], -0.5, x_right) + "plot " + rows +
               " using \"x\":\"row\":\"half_width\":(0.42):\"value\" with boxxyerror fill "
               "solid 1.0 noborder fillcolor palette, \\\n     " +
               rows + " using \"x\":\"row\":(strcol(\"count\")) with labels\n";
      });
  return {{"spectrum-atlas.csv", table.str()},
          {"spectrum-atlas.gp", atlas},
          {"spectrum-atlas-counts.gp", counts}};
}
} // namespace sphfem

#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sphfem
{
/// A gnuplot script written next to the CSV it plots, readable and meant to be restyled:
/// it renders `<name>.svg` and `<name>.png` when run with `gnuplot <name>.gp` in its directory.
class GnuplotScript
{
public:
  GnuplotScript(std::string name, std::string title);

  /// A line of settings (`set xlabel "n/N"`, `set logscale xy`, ...).
  GnuplotScript& set(const std::string& line);

  /// One curve: `data` plotted with `using` and `style`, named `title` in the legend.
  GnuplotScript& curve(const std::string& data,
                       const std::string& using_columns,
                       const std::string& style,
                       const std::string& title);

  /// One curve of the data rows `first` to `last` (from 0, the header not counted): gnuplot
  /// evaluates only those, where a `rows_of` filter evaluates every row of the file for every
  /// curve (minutes for a sweep of a hundred spectra).
  GnuplotScript& curve_of_rows(const std::string& data,
                               std::size_t first,
                               std::size_t last,
                               const std::string& using_columns,
                               const std::string& style,
                               const std::string& title);

  /// A function drawn as a curve, e.g. a reference slope.
  GnuplotScript&
  function(const std::string& expression, const std::string& style, const std::string& title);

  const std::string& name() const { return script_name; }
  std::string file_name() const { return script_name + ".gp"; }
  std::string str() const;

  /// The `using` expression that plots, for the rows of one method (CSV column "method"), the
  /// column named `x` against the expression `y` (such as `column("omega_ratio")`).
  static std::string rows_of(const std::string& method, const std::string& x, const std::string& y);

private:
  std::string script_name;
  std::string title;
  std::vector<std::string> settings;
  std::vector<std::string> curves;
};
} // namespace sphfem

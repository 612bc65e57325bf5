#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/convergence_tools.h>

#include <deal.II/base/convergence_table.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sphfem
{
void declare_resolutions(dealii::ParameterHandler& prm,
                         const std::string& default_value,
                         const unsigned int dim)
{
  declare_entry(prm, "Resolutions", default_value,
                dealii::Patterns::List(dealii::Patterns::Integer(dim == 1 ? 2 : 0)),
                dim == 1 ? "Increasing numbers of intervals n, h = L / n: elements for FEM (p n + "
                           "1 nodes), spacings for particles (n + 1 particles)."
                         : "Increasing resolutions: cells along each edge of a box or each side "
                           "of the L-shape's square (h = L_1 / n, or 2a / n), or refinements of "
                           "a ball (h = 2R / (3 2^n)).");
}

std::vector<unsigned int> parse_resolutions(dealii::ParameterHandler& prm)
{
  std::vector<unsigned int> resolutions;
  for (const auto& entry : dealii::Utilities::split_string_list(prm.get("Resolutions")))
    resolutions.push_back(dealii::Utilities::string_to_int(entry));
  if (resolutions.empty())
    throw InputError("entry 'Resolutions' is empty; list increasing numbers of intervals");
  for (std::size_t k = 1; k < resolutions.size(); ++k)
    if (resolutions[k] <= resolutions[k - 1])
      throw InputError("entry 'Resolutions' = '" + prm.get("Resolutions") +
                       "' must increase strictly; it has " + std::to_string(resolutions[k - 1]) +
                       " before " + std::to_string(resolutions[k]));
  return resolutions;
}

std::vector<double> observed_rates(const std::vector<double>& h, const std::vector<double>& errors)
{
  std::vector<double> rates(errors.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 1; k < errors.size(); ++k)
    if (errors[k] > 0.0 && errors[k - 1] > 0.0)
      rates[k] = std::log(errors[k - 1] / errors[k]) / std::log(h[k - 1] / h[k]);
  return rates;
}

GnuplotScript
log_log_error_plot(const std::string& name, const std::string& title, const std::string& ylabel)
{
  GnuplotScript plot(name, title);
  plot.set("set logscale xy")
      .set("set format y \"%.0e\"")
      .set("set xlabel \"h\"")
      .set("set ylabel \"" + ylabel + "\"");
  return plot;
}

void ReferenceSlopes::add(const double slope)
{
  if (slope > 0.0)
    slopes.insert(slope);
}

void ReferenceSlopes::anchor_at(const double h, const double error)
{
  if (h > anchor_h)
  {
    anchor_h = h;
    anchor_error = error;
  }
}

void ReferenceSlopes::draw(GnuplotScript& plot) const
{
  for (const double slope : slopes)
  {
    std::ostringstream expression, title;
    expression << std::setprecision(17) << anchor_error << " * (x / " << anchor_h << ")**" << slope;
    title << "slope " << slope;
    plot.function(expression.str(), "with lines dashtype 2 linewidth 1.5 linecolor rgb \"#555555\"",
                  title.str());
  }
}

std::string
convergence_tables_text(const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables)
{
  std::ostringstream out;
  for (auto [title, table] : tables)
  {
    out << title << "\n";
    table.write_text(out);
    out << "\n";
  }
  return out.str();
}

std::string convergence_tables_latex(
    const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables)
{
  std::ostringstream out;
  out << "\\documentclass{article}\n\\begin{document}\n";
  for (auto [title, table] : tables)
  {
    out << "\\section*{" << title << "}\n";
    table.write_tex(out, false);
  }
  out << "\\end{document}\n";
  return out.str();
}
} // namespace sphfem

#pragma once

#include <sphfem/output/gnuplot_script.h>

#include <set>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
class ConvergenceTable;
} // namespace dealii

namespace sphfem
{
/// Declares `Resolutions`: the resolutions a study sweeps in `dim` dimensions, numbers of
/// intervals (elements, or particle spacings) h = L / n, or refinements of a ball.
void declare_resolutions(dealii::ParameterHandler& prm,
                         const std::string& default_value,
                         unsigned int dim);

/// Reads `Resolutions`; throws InputError unless they increase.
std::vector<unsigned int> parse_resolutions(dealii::ParameterHandler& prm);

/// log(e_k-1 / e_k) / log(h_k-1 / h_k) for k >= 1; NaN first, and where an error is zero.
std::vector<double> observed_rates(const std::vector<double>& h, const std::vector<double>& errors);

/// A log-log plot of an error against h, its axes set and labelled.
GnuplotScript
log_log_error_plot(const std::string& name, const std::string& title, const std::string& ylabel);

/// The reference slopes of a log-log error plot: 1 and 2, and those added for FEM degrees,
/// drawn as dashed lines C h^s, labelled "slope s", through the error at the coarsest
/// resolution seen.
class ReferenceSlopes
{
public:
  /// Slopes of zero or less are not drawn.
  void add(double slope);
  /// Keeps the point of largest h as the anchor.
  void anchor_at(double h, double error);
  void draw(GnuplotScript& plot) const;

private:
  std::set<double> slopes = {1.0, 2.0};
  double anchor_h = 0.0;
  double anchor_error = 0.0;
};

/// `tables` (each titled) as one text file and one LaTeX document, rates computed by deal.II's
/// ConvergenceTable against the column "n" with dimension 1.
std::string convergence_tables_text(
    const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables);
std::string convergence_tables_latex(
    const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables);
} // namespace sphfem

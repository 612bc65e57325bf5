#pragma once

#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
class ConvergenceTable;
} // namespace dealii

namespace sphfem
{
class GnuplotScript;

/// Declares `Resolutions`: the numbers of intervals (elements, or particle spacings) a study
/// sweeps, h = L / n.
void declare_resolutions(dealii::ParameterHandler& prm, const std::string& default_value);

/// Reads `Resolutions`; throws InputError unless they increase.
std::vector<unsigned int> parse_resolutions(dealii::ParameterHandler& prm);

/// log(e_k-1 / e_k) / log(h_k-1 / h_k) for k >= 1; NaN first, and where an error is zero.
std::vector<double> observed_rates(const std::vector<double>& h, const std::vector<double>& errors);

/// Dashed lines C h^s for each slope s, through (h_anchor, e_anchor), labelled "slope s".
void add_reference_slopes(GnuplotScript& plot,
                          const std::vector<double>& slopes,
                          double h_anchor,
                          double e_anchor);

/// `tables` (each titled) as one text file and one LaTeX document, rates computed by deal.II's
/// ConvergenceTable against the column "n" with dimension 1.
std::string convergence_tables_text(
    const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables);
std::string convergence_tables_latex(
    const std::vector<std::pair<std::string, dealii::ConvergenceTable>>& tables);
} // namespace sphfem

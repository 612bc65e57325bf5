#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/convergence_tools.h>

#include <deal.II/base/convergence_table.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

namespace sphfem
{
namespace
{
std::pair<BoundaryKind, BoundaryKind> end_kinds(const std::string& case_name)
{
  const auto kind = [](const std::string& name) {
    return name == "dirichlet" ? BoundaryKind::dirichlet : BoundaryKind::neumann;
  };
  const auto dash = case_name.find('-');
  return {kind(case_name.substr(0, dash)), kind(case_name.substr(dash + 1))};
}

/// The `convergence` study (seed Figure 2): the static problem for a list of resolutions and
/// end-condition cases, errors and observed rates per method.
class ConvergenceStudy : public Study
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_resolutions(prm, "10, 20, 40, 80, 160, 320, 640, 1280, 2560");
    declare_entry(
        prm, "Cases", "dirichlet-dirichlet, dirichlet-neumann",
        dealii::Patterns::MultipleSelection(
            "dirichlet-dirichlet|dirichlet-neumann|neumann-dirichlet"),
        "End conditions, left-right. The load and the exact solution are those of 'Static "
        "problem'; the end values come from its 'Exact solution' (dirichlet) and 'Exact "
        "derivative' (neumann).");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    resolutions = parse_resolutions(prm);
    cases = dealii::Utilities::split_string_list(prm.get("Cases"));
  }

  StudyOutput run(const RunDescription& run, RunLog& log) const override
  {
    CsvTable table({"method", "case", "N", "h", "error_max", "error_l2", "rate_max", "rate_l2"});
    std::vector<std::pair<std::string, dealii::ConvergenceTable>> convergence_tables;
    std::ostringstream summary;
    summary << "## Convergence of the static problem\n\n"
            << "-EA u'' = " << run.static_problem.load
            << " against u = " << run.static_problem.exact_solution
            << ". Observed rates between the two finest resolutions. Data: "
               "[convergence.csv](convergence.csv); "
               "tables [convergence.txt](convergence.txt), [convergence.tex](convergence.tex).\n\n"
            << "| method | case | finest N | max error | L2 error | rate (max) | rate (L2) |\n"
            << "|---|---|---|---|---|---|---|\n";

    GnuplotScript plot =
        log_log_error_plot("convergence", "Static problem: max nodal error against h", "max error");
    ReferenceSlopes slopes;

    log.begin("convergence", run.methods.size() * cases.size() * resolutions.size());
    for (const auto& configuration : run.methods)
      for (const auto& case_name : cases)
      {
        const auto [left, right] = end_kinds(case_name);
        const StaticProblem problem = [&, left = left, right = right] {
          try
          {
            return run.static_problem.with_case(left, right, run.bar);
          }
          catch (const InputError& error)
          {
            throw InputError(run.parameter_file + ": case " + case_name + ": " + error.what());
          }
        }();
        std::vector<double> h, error_max, error_l2;
        std::vector<unsigned int> n_unknowns;
        dealii::ConvergenceTable convergence;
        for (const unsigned int n : resolutions)
        {
          const StaticSolution solution = for_configuration(run, configuration, [&] {
            const auto timing = log.stage("convergence/" + configuration.label + "/" + case_name);
            return configuration.method->solve_static(run.bar, problem, n);
          });
          h.push_back(run.bar.length / n);
          n_unknowns.push_back(solution.n_unknowns);
          error_max.push_back(solution.error_max);
          error_l2.push_back(solution.error_l2);
          convergence.add_value("n", n);
          convergence.add_value("N", solution.n_unknowns);
          convergence.add_value("h", h.back());
          convergence.add_value("max error", solution.error_max);
          convergence.add_value("L2 error", solution.error_l2);

          std::ostringstream line;
          line << configuration.label << ", " << case_name << ", N = " << solution.n_unknowns
               << ": max error " << std::setprecision(3) << solution.error_max;
          log.step_done(line.str());
        }
        const auto rate_max = observed_rates(h, error_max), rate_l2 = observed_rates(h, error_l2);
        for (std::size_t k = 0; k < h.size(); ++k)
          table.new_row()
              .add(configuration.label)
              .add(case_name)
              .add(n_unknowns[k])
              .add(h[k])
              .add(error_max[k])
              .add(error_l2[k])
              .add(rate_max[k])
              .add(rate_l2[k]);

        for (const std::string column : {"h", "max error", "L2 error"})
          convergence.set_scientific(column, true);
        convergence.evaluate_convergence_rates("max error", "n",
                                               dealii::ConvergenceTable::reduction_rate_log2, 1);
        convergence.evaluate_convergence_rates("L2 error", "n",
                                               dealii::ConvergenceTable::reduction_rate_log2, 1);
        convergence_tables.emplace_back(configuration.label + ", " + case_name, convergence);

        summary << std::setprecision(3) << "| " << configuration.label << " | " << case_name
                << " | " << resolutions.back() << " intervals | " << error_max.back() << " | "
                << error_l2.back() << " | " << std::fixed << std::setprecision(2) << rate_max.back()
                << " | " << rate_l2.back() << " |\n"
                << std::defaultfloat;

        plot.curve("convergence.csv",
                   "4:(strcol(1) eq \"" + configuration.label + "\" && strcol(2) eq \"" +
                       case_name + "\" ? $5 : 1/0)",
                   "with linespoints linewidth 2", configuration.label + ", " + case_name);
        if (configuration.method->polynomial_degree() > 0)
          slopes.add(configuration.method->polynomial_degree() + 1.0);
        slopes.anchor_at(h.front(), error_max.front());
      }
    slopes.draw(plot);

    StudyOutput output;
    output.files = {{"convergence.csv", table.str()},
                    {"convergence.txt", convergence_tables_text(convergence_tables)},
                    {"convergence.tex", convergence_tables_latex(convergence_tables)},
                    {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

private:
  std::vector<unsigned int> resolutions;
  std::vector<std::string> cases;
};
} // namespace

SPHFEM_REGISTER_STUDY(ConvergenceStudy,
                      "convergence",
                      "the static problem for a list of resolutions and end conditions: errors "
                      "and observed rates in convergence.csv, .txt and .tex")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/convergence_tools.h>
#include <sphfem/studies/parallel_tasks.h>
#include <sphfem/studies/solve_static.h>

#include <deal.II/base/convergence_table.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace sphfem
{
namespace
{
/// One method and case, swept over the resolutions.
template <int dim>
struct ConvergenceRecord
{
  std::string label;
  std::string case_name;
  unsigned int polynomial_degree;
  std::vector<unsigned int> resolutions;
  std::vector<StaticSolution<dim>> solutions;
};

/// The `convergence` study (seed Figure 2): the static problem for a list of resolutions and
/// boundary-condition cases, errors and observed rates per method.
template <int dim>
class ConvergenceStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_resolutions(
        prm, dim == 1 ? "10, 20, 40, 80, 160, 320, 640, 1280, 2560" : "4, 8, 16, 32", dim);
    declare_entry(prm, "Cases",
                  dim == 1 ? "dirichlet-dirichlet, dirichlet-neumann" : "dirichlet, mixed",
                  dealii::Patterns::MultipleSelection(StaticProblem<dim>::case_names()),
                  dim == 1 ? "End conditions, left-right. The load and the exact solution are "
                             "those of 'Static problem'; the end values come from its 'Exact "
                             "solution' (dirichlet) and 'Exact derivative' (neumann)."
                           : "dirichlet: u prescribed on the whole boundary; mixed: the "
                             "conditions of 'Static problem/Boundary conditions'. The load, the "
                             "exact solution and the data come from subsection Static problem.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    resolutions = parse_resolutions(prm);
    cases = dealii::Utilities::split_string_list(prm.get("Cases"));
  }

  void check(const RunDescription<dim>& run) const override
  {
    run.static_problem.check(run.domain);
    for (const unsigned int n : resolutions)
      run.check_resolution(n, "Resolutions");
    for (const auto& case_name : cases)
      problem_of(run, case_name);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    // Each case's problem once, for every configuration.
    std::vector<StaticProblem<dim>> problems;
    for (const auto& case_name : cases)
      problems.push_back(problem_of(run, case_name));
    const ParallelPlan plan = announced_plan(
        run, log, "convergence", run.methods.size() * cases.size() * resolutions.size(),
        *std::max_element(resolutions.begin(), resolutions.end()));
    using Records = std::vector<ConvergenceRecord<dim>>;
    const std::vector<Records> by_configuration = records_of_configurations<Records>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          const auto& configuration = run.methods[c];
          Records records;
          for (std::size_t k = 0; k < cases.size(); ++k)
          {
            const std::string& case_name = cases[k];
            const StaticProblem<dim>& problem = problems[k];
            ConvergenceRecord<dim> record{configuration.label,
                                          case_name,
                                          configuration.method->polynomial_degree(),
                                          resolutions,
                                          {}};
            for (const unsigned int n : resolutions)
            {
              record.solutions.push_back(for_configuration(run, configuration, [&] {
                const auto timing =
                    log.stage("convergence/" + configuration.label + "/" + case_name);
                return solve_static(*configuration.method, run.domain, problem, n);
              }));
              std::ostringstream line;
              line << configuration.label << ", " << case_name
                   << ", N = " << record.solutions.back().n_unknowns << ": max error "
                   << std::setprecision(3) << record.solutions.back().error_max;
              lines.push_back(line.str());
            }
            records.push_back(std::move(record));
          }
          return records;
        });
    Records records;
    for (const auto& of_configuration : by_configuration)
      records.insert(records.end(), of_configuration.begin(), of_configuration.end());
    return render(run, records);
  }

private:
  StaticProblem<dim> problem_of(const RunDescription<dim>& run, const std::string& case_name) const
  {
    try
    {
      return run.static_problem.with_case(case_name, run.domain);
    }
    catch (const InputError& error)
    {
      throw InputError("case " + case_name + ": " + error.what());
    }
  }

  StudyOutput render(const RunDescription<dim>& run,
                     const std::vector<ConvergenceRecord<dim>>& records) const
  {
    CsvTable table({"method", "case", "N", "h", "error_max", "error_l2", "rate_max", "rate_l2",
                    "error_h1", "rate_h1"});
    std::vector<std::pair<std::string, dealii::ConvergenceTable>> convergence_tables;
    std::ostringstream summary;
    summary << "## Convergence of the static problem\n\n"
            << (dim == 1 ? "-EA u'' = " : "-T lap u = ") << run.static_problem.load
            << " against u = " << run.static_problem.exact_solution
            << ". Observed rates between the two finest resolutions. Data: "
               "[convergence.csv](convergence.csv); "
               "tables [convergence.txt](convergence.txt), [convergence.tex](convergence.tex).\n\n"
            << "| method | case | finest N | max error | L2 error | rate (max) | rate (L2) | rate "
               "(H1) |\n"
            << "|---|---|---|---|---|---|---|---|\n";

    GnuplotScript plot =
        log_log_error_plot("convergence", "Static problem: max nodal error against h", "max error");
    ReferenceSlopes slopes;
    for (const auto& record : records)
    {
      std::vector<double> h, error_max, error_l2, error_h1;
      for (std::size_t k = 0; k < record.solutions.size(); ++k)
      {
        h.push_back(run.domain.spacing(record.resolutions[k]));
        error_max.push_back(record.solutions[k].error_max);
        error_l2.push_back(record.solutions[k].error_l2);
        error_h1.push_back(record.solutions[k].error_h1);
      }
      const auto rate_max = observed_rates(h, error_max), rate_l2 = observed_rates(h, error_l2),
                 rate_h1 = observed_rates(h, error_h1);
      dealii::ConvergenceTable convergence;
      for (std::size_t k = 0; k < h.size(); ++k)
      {
        table.new_row()
            .add(record.label)
            .add(record.case_name)
            .add(record.solutions[k].n_unknowns)
            .add(h[k])
            .add(error_max[k])
            .add(error_l2[k])
            .add(rate_max[k])
            .add(rate_l2[k])
            .add(error_h1[k])
            .add(rate_h1[k]);
        convergence.add_value("n", record.resolutions[k]);
        if (run.domain.resolution_is_refinement_level())
          convergence.add_value("1/h", 1.0 / h[k]);
        convergence.add_value("N", record.solutions[k].n_unknowns);
        convergence.add_value("h", h[k]);
        convergence.add_value("max error", error_max[k]);
        convergence.add_value("L2 error", error_l2[k]);
      }
      for (const std::string column : {"h", "max error", "L2 error"})
        convergence.set_scientific(column, true);
      // The rates against the number of intervals, or for a refined ball against 1 / h.
      for (const std::string column : {"max error", "L2 error"})
        convergence.evaluate_convergence_rates(
            column, run.domain.resolution_is_refinement_level() ? "1/h" : "n",
            dealii::ConvergenceTable::reduction_rate_log2, 1);
      convergence_tables.emplace_back(record.label + ", " + record.case_name, convergence);

      summary << std::setprecision(3) << "| " << record.label << " | " << record.case_name << " | "
              << record.resolutions.back()
              << (run.domain.resolution_is_refinement_level() ? " refinements" : " intervals")
              << " | " << error_max.back() << " | " << error_l2.back() << " | " << std::fixed
              << std::setprecision(2) << rate_max.back() << " | " << rate_l2.back() << " | "
              << rate_h1.back() << " |\n"
              << std::defaultfloat;

      plot.curve("convergence.csv",
                 "\"h\":(strcol(\"method\") eq \"" + record.label + "\" && strcol(\"case\") eq \"" +
                     record.case_name + "\" ? column(\"error_max\") : 1/0)",
                 "with linespoints linewidth 2", record.label + ", " + record.case_name);
      if (record.polynomial_degree > 0)
        slopes.add(record.polynomial_degree + 1.0);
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

  std::vector<unsigned int> resolutions;
  std::vector<std::string> cases;
};
} // namespace

SPHFEM_REGISTER_STUDY(ConvergenceStudy,
                      "convergence",
                      "the static problem for a list of resolutions and boundary conditions: "
                      "errors and observed rates in convergence.csv, .txt and .tex")
} // namespace sphfem

#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>

#include <deal.II/base/parameter_handler.h>

#include <sstream>

namespace sphfem
{
namespace
{
/// The `static` study: every method solves the static problem once, at its own resolution;
/// errors in static.csv.
class StaticStudy : public Study
{
public:
  static void declare_parameters(dealii::ParameterHandler&) {}

  void parse_parameters(dealii::ParameterHandler&) override {}

  StudyOutput run(const RunDescription& run, RunLog& log) const override
  {
    CsvTable table({"method", "case", "N", "h", "error_max", "error_l2"});
    std::ostringstream summary;
    summary << "## Static problem, " << run.static_problem.case_name() << "\n\n"
            << "-EA u'' = " << run.static_problem.load
            << " against u = " << run.static_problem.exact_solution
            << ", each method at its own resolution. Data: [static.csv](static.csv).\n\n"
            << "| method | N | h | max nodal error | L2 error |\n|---|---|---|---|---|\n";
    log.begin("static", run.methods.size());
    for (const auto& configuration : run.methods)
    {
      const StaticSolution solution = for_configuration(run, configuration, [&] {
        const auto timing = log.stage("static/" + configuration.label);
        return configuration.method->solve_static(run.bar, run.static_problem,
                                                  configuration.method->resolution());
      });
      table.new_row()
          .add(configuration.label)
          .add(run.static_problem.case_name())
          .add(solution.n_unknowns)
          .add(solution.spacing)
          .add(solution.error_max)
          .add(solution.error_l2);
      summary << "| " << configuration.label << " | " << solution.n_unknowns << " | "
              << solution.spacing << " | " << solution.error_max << " | " << solution.error_l2
              << " |\n";

      std::ostringstream line;
      line << configuration.label << " (" << configuration.method->description() << "), "
           << run.static_problem.case_name() << ": max nodal error " << solution.error_max
           << ", L2 error " << solution.error_l2;
      log.step_done(line.str());
    }
    StudyOutput output;
    output.files = {{"static.csv", table.str()}};
    output.summary = summary.str();
    return output;
  }
};
} // namespace

SPHFEM_REGISTER_STUDY(StaticStudy,
                      "static",
                      "the static problem -EA u'' = f solved once per method; errors in static.csv")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/field_output.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/studies/mode_shape_output.h>
#include <sphfem/studies/parallel_tasks.h>
#include <sphfem/studies/solve_static.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>

#include <iomanip>
#include <sstream>

namespace sphfem
{
namespace
{
/// The `static` study: every method solves the static problem once, at its own resolution;
/// errors in static.csv, and if asked the solutions and their errors as VTU and pictures.
template <int dim>
class StaticStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Write solutions", "false", dealii::Patterns::Bool(),
                  "Write each configuration's solution u_h and its error u_h - u at the nodes or "
                  "particles as static-<label>.vtu (ParaView) and static-<label>.png.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    write_solutions = prm.get_bool("Write solutions");
  }

  void check(const RunDescription<dim>& run) const override
  {
    run.static_problem.check(run.domain);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    struct Record
    {
      std::string label;
      std::string description;
      StaticSolution<dim> solution;
    };
    const ParallelPlan plan = announced_plan(run, log, "static", run.methods.size());
    const std::vector<Record> records = records_of_configurations<Record>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          const auto& configuration = run.methods[c];
          Record record{configuration.label, configuration.method->description(run.domain),
                        for_configuration(run, configuration, [&] {
                          const auto timing = log.stage("static/" + configuration.label);
                          return solve_static(*configuration.method, run.domain, run.static_problem,
                                              configuration.method->resolution(run.domain));
                        })};
          std::ostringstream line;
          line << configuration.label << " (" << record.description << "), "
               << run.static_problem.case_name() << ": max nodal error "
               << record.solution.error_max << ", L2 error " << record.solution.error_l2;
          lines.push_back(line.str());
          return record;
        });

    // The records rendered.
    // The columns other tools read; the H1 error, where a method has one, is in the summary.
    CsvTable table({"method", "case", "N", "h", "error_max", "error_l2"});
    std::ostringstream summary;
    summary << "## Static problem, " << run.static_problem.case_name() << "\n\n"
            << (run.static_problem.n_components > 1 ? "-div sigma = "
                : dim == 1                          ? "-EA u'' = "
                                                    : "-T lap u = ")
            << run.static_problem.load << " against u = " << run.static_problem.exact_solution
            << ", each method at its own resolution. Data: [static.csv](static.csv).\n\n"
            << "| method | N | h | max nodal error | L2 error | H1 error |\n"
            << "|---|---|---|---|---|---|\n";
    StudyOutput output;
    const auto exact = run.static_problem.make_exact_solution(run.domain);
    for (const Record& record : records)
    {
      const StaticSolution<dim>& solution = record.solution;
      table.new_row()
          .add(record.label)
          .add(run.static_problem.case_name())
          .add(solution.n_unknowns)
          .add(solution.spacing)
          .add(solution.error_max)
          .add(solution.error_l2);
      summary << "| " << record.label << " | " << solution.n_unknowns << " | " << solution.spacing
              << " | " << solution.error_max << " | " << solution.error_l2 << " | "
              << solution.error_h1 << " |\n";
      if (write_solutions)
      {
        std::vector<Field> fields = {{"u", solution.values}, {"error", {}}};
        for (std::size_t i = 0; i < solution.values.size(); ++i)
          fields[1].values.push_back(
              solution.values[i] -
              exact->value(solution.coordinates[i],
                           solution.components.empty() ? 0 : solution.components[i]));
        const std::string name = "static-" + record.label;
        if (solution.field_output)
          for (const auto& file : solution.field_output->vtu(name, fields))
            output.files.push_back(file);
        // The contact sheet scales each field to its largest magnitude.
        for (Field& field : fields)
        {
          double largest = 0.0;
          for (const double value : field.values)
            largest = std::max(largest, std::abs(value));
          if (largest > 0.0)
            for (double& value : field.values)
              value /= largest;
          std::ostringstream caption;
          caption << (field.name == "u" ? "u_h" : "u_h - u") << " (largest magnitude "
                  << std::setprecision(3) << largest << ")";
          field.caption = caption.str();
          field.name += "_scaled";
        }
        std::vector<ResultFile> sheet;
        if constexpr (dim > 1)
          if (!solution.components.empty())
            sheet = deformed_sheet<dim>(name,
                                        record.label + ": u_h and its error as displacements, "
                                                       "each drawn to a tenth of the body",
                                        solution.coordinates, solution.components, fields);
        if (sheet.empty())
          sheet = contact_sheet<dim>(name, record.label + ": u_h and its error, each scaled to 1",
                                     solution.coordinates, fields);
        output.files.insert(output.files.end(), sheet.begin(), sheet.end());
        output.plots.push_back(name);
      }
    }
    output.files.insert(output.files.begin(), {"static.csv", table.str()});
    output.summary = summary.str();
    return output;
  }

private:
  bool write_solutions = false;
};
} // namespace

SPHFEM_REGISTER_STUDY(StaticStudy,
                      "static",
                      "the static problem -T lap u = f (-EA u'' = f, -div sigma = f) solved once "
                      "per method; "
                      "errors in static.csv")
} // namespace sphfem

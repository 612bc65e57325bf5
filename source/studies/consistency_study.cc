#include <sphfem/core/domain.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/convergence_tools.h>
#include <sphfem/studies/parallel_tasks.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sphfem
{
namespace
{
/// Max errors of one method's derivatives at one resolution; NaN where no point is interior.
struct DerivativeErrors
{
  unsigned int n_points = 0;
  double first_all = 0, first_interior = 0, second_all = 0, second_interior = 0;
};

struct ConsistencyRecord
{
  std::string label;
  unsigned int polynomial_degree;
  std::vector<double> h;
  std::vector<DerivativeErrors> errors;
};

/// The entry names: the derivatives of a 1D function, the gradient and Laplacian otherwise.
template <int dim>
struct Entries
{
  static const char* first() { return dim == 1 ? "First derivative" : "Gradient"; }
  static const char* second() { return dim == 1 ? "Second derivative" : "Laplacian"; }
};

/// The `operator-consistency` study: how well each method's gradient (D1) and Laplacian (D2)
/// reproduce those of a given function, over all points and over the interior ones, for a
/// list of resolutions.
template <int dim>
class ConsistencyStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_resolutions(prm, dim == 1 ? "10, 20, 40, 80, 160, 320, 640" : "4, 8, 16, 32", dim);
    declare_entry(prm, "Function",
                  dim == 1   ? "sin(pi*x)"
                  : dim == 2 ? "sin(pi*x)*sin(pi*y)"
                             : "sin(pi*x)*sin(pi*y)*sin(pi*z)",
                  dealii::Patterns::Anything(),
                  "The function f the operators differentiate (muparser syntax with x" +
                      std::string(dim == 1   ? ""
                                  : dim == 2 ? ", y"
                                             : ", y, z") +
                      ", pi, L, T, EA, rho).");
    declare_entry(prm, Entries<dim>::first(),
                  dim == 1 ? "pi*cos(pi*x)"
                  : dim == 2
                      ? "pi*cos(pi*x)*sin(pi*y); pi*sin(pi*x)*cos(pi*y)"
                      : "pi*cos(pi*x)*sin(pi*y)*sin(pi*z); pi*sin(pi*x)*cos(pi*y)*sin(pi*z); "
                        "pi*sin(pi*x)*sin(pi*y)*cos(pi*z)",
                  dealii::Patterns::Anything(),
                  dim == 1 ? "f'(x), checked against f."
                           : "grad f, its components separated by ';', checked against f.");
    declare_entry(prm, Entries<dim>::second(),
                  dim == 1   ? "-pi^2*sin(pi*x)"
                  : dim == 2 ? "-2*pi^2*sin(pi*x)*sin(pi*y)"
                             : "-3*pi^2*sin(pi*x)*sin(pi*y)*sin(pi*z)",
                  dealii::Patterns::Anything(),
                  dim == 1 ? "f''(x), checked against f'." : "lap f, checked against grad f.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    resolutions = parse_resolutions(prm);
    function = prm.get("Function");
    first_derivative = prm.get(Entries<dim>::first());
    second_derivative = prm.get(Entries<dim>::second());
  }

  void check(const RunDescription<dim>& run) const override
  {
    for (const unsigned int n : resolutions)
      run.check_resolution(n, "Resolutions");
    functions(run);
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    // Parsed once, for every configuration (a FunctionParser is evaluated by any thread).
    const Functions exact = functions(run);
    const ParallelPlan plan =
        announced_plan(run, log, "operator-consistency", run.methods.size() * resolutions.size(),
                       *std::max_element(resolutions.begin(), resolutions.end()));
    const std::vector<ConsistencyRecord> records = records_of_configurations<ConsistencyRecord>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          const auto& [f, df, ddf] = exact;
          const auto& configuration = run.methods[c];
          ConsistencyRecord record{
              configuration.label, configuration.method->polynomial_degree(), {}, {}};
          for (const unsigned int n : resolutions)
          {
            const DerivativeSample<dim> sample = for_configuration(run, configuration, [&] {
              const auto timing = log.stage("operator-consistency/" + configuration.label);
              return configuration.method->derivatives(run.domain, *f, n);
            });
            record.h.push_back(run.domain.spacing(n));
            record.errors.push_back(errors_of(sample, *df, *ddf));
            std::ostringstream line;
            line << configuration.label << ", N = " << record.errors.back().n_points
                 << ": D2 max error " << std::setprecision(3) << record.errors.back().second_all;
            lines.push_back(line.str());
          }
          return record;
        });
    return render(records);
  }

private:
  using Functions = std::array<std::unique_ptr<dealii::Function<dim, double>>, 3>;

  /// f, its gradient and its Laplacian, each checked against the one before.
  Functions functions(const RunDescription<dim>& run) const
  {
    Functions result;
    result[0] = parse_expression(function, run.domain, "Function");
    result[1] = parse_expression(first_derivative, run.domain, Entries<dim>::first(), dim);
    result[2] = parse_expression(second_derivative, run.domain, Entries<dim>::second());
    check_gradient(*result[0], *result[1], run.domain, "Function", Entries<dim>::first());
    if (dim == 1)
      check_gradient(*result[1], *result[2], run.domain, Entries<dim>::first(),
                     Entries<dim>::second());
    else
      check_divergence(*result[1], *result[2], run.domain, Entries<dim>::first(),
                       Entries<dim>::second());
    return result;
  }

  static DerivativeErrors errors_of(const DerivativeSample<dim>& sample,
                                    const dealii::Function<dim, double>& gradient,
                                    const dealii::Function<dim, double>& laplacian)
  {
    DerivativeErrors e;
    e.n_points = sample.coordinates.size();
    bool has_interior = false;
    for (std::size_t i = 0; i < sample.coordinates.size(); ++i)
    {
      const dealii::Point<dim>& x = sample.coordinates[i];
      double first_squared = 0.0;
      for (unsigned int d = 0; d < dim; ++d)
        first_squared += std::pow(sample.gradient[i][d] - gradient.value(x, d), 2);
      const double first = dim == 1 ? std::abs(sample.gradient[i][0] - gradient.value(x, 0))
                                    : std::sqrt(first_squared);
      const double second = std::abs(sample.laplacian[i] - laplacian.value(x));
      e.first_all = std::max(e.first_all, first);
      e.second_all = std::max(e.second_all, second);
      if (sample.interior[i])
      {
        has_interior = true;
        e.first_interior = std::max(e.first_interior, first);
        e.second_interior = std::max(e.second_interior, second);
      }
    }
    if (!has_interior)
      e.first_interior = e.second_interior = std::numeric_limits<double>::quiet_NaN();
    return e;
  }

  StudyOutput render(const std::vector<ConsistencyRecord>& records) const
  {
    CsvTable table({"method", "N", "h", "error_d1_max", "error_d1_interior", "error_d2_max",
                    "error_d2_interior", "rate_d1_max", "rate_d1_interior", "rate_d2_max",
                    "rate_d2_interior"});
    std::ostringstream summary;
    summary
        << "## Operator consistency\n\n"
        << "Max errors of " << (dim == 1 ? "D1 and D2" : "the gradient (D1) and the Laplacian (D2)")
        << " applied to f = " << function
        << ", over all points and over the interior ones (for particles, two supports from the "
           "boundary; for elements, outside the cells at the boundary), and the observed rates "
           "between the two finest resolutions. Data: [consistency.csv](consistency.csv).\n\n"
        << "| method | finest N | D1 max | D1 interior | D2 max | D2 interior | rate D1 | rate D1 "
           "int. | rate D2 | "
           "rate D2 int. |\n|---|---|---|---|---|---|---|---|---|---|\n";
    GnuplotScript plot =
        log_log_error_plot("consistency",
                           std::string(dim == 1 ? "Second derivative" : "Laplacian") + " of " +
                               function + ": max error against h",
                           "max error");
    ReferenceSlopes slopes;
    for (const ConsistencyRecord& record : records)
    {
      const auto column = [&](double DerivativeErrors::*member) {
        std::vector<double> values;
        for (const auto& e : record.errors)
          values.push_back(e.*member);
        return values;
      };
      const auto d1 = column(&DerivativeErrors::first_all),
                 d1_in = column(&DerivativeErrors::first_interior),
                 d2 = column(&DerivativeErrors::second_all),
                 d2_in = column(&DerivativeErrors::second_interior);
      const auto& h = record.h;
      const auto r1 = observed_rates(h, d1), r1_in = observed_rates(h, d1_in),
                 r2 = observed_rates(h, d2), r2_in = observed_rates(h, d2_in);
      for (std::size_t k = 0; k < h.size(); ++k)
        table.new_row()
            .add(record.label)
            .add(record.errors[k].n_points)
            .add(h[k])
            .add(d1[k])
            .add(d1_in[k])
            .add(d2[k])
            .add(d2_in[k])
            .add(r1[k])
            .add(r1_in[k])
            .add(r2[k])
            .add(r2_in[k]);
      summary << std::setprecision(3) << "| " << record.label << " | "
              << record.errors.back().n_points << " | " << d1.back() << " | " << d1_in.back()
              << " | " << d2.back() << " | " << d2_in.back() << " | " << std::fixed
              << std::setprecision(2) << r1.back() << " | " << r1_in.back() << " | " << r2.back()
              << " | " << r2_in.back() << " |\n"
              << std::defaultfloat;

      plot.curve("consistency.csv",
                 GnuplotScript::rows_of(record.label, "h", "column(\"error_d2_max\")"),
                 "with linespoints linewidth 2", record.label + ", all");
      plot.curve("consistency.csv",
                 GnuplotScript::rows_of(record.label, "h", "column(\"error_d2_interior\")"),
                 "with linespoints dashtype 2", record.label + ", interior");
      if (record.polynomial_degree > 0)
        slopes.add(record.polynomial_degree - 1.0);
      slopes.anchor_at(h.front(), d2.front());
    }
    slopes.draw(plot);

    StudyOutput output;
    output.files = {{"consistency.csv", table.str()}, {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

  std::vector<unsigned int> resolutions;
  std::string function, first_derivative, second_derivative;
};
} // namespace

SPHFEM_REGISTER_STUDY(ConsistencyStudy,
                      "operator-consistency",
                      "the gradient (D1) and Laplacian (D2) of every method applied to a given "
                      "function, max errors over all and over interior points, with rates, in "
                      "consistency.csv")
} // namespace sphfem

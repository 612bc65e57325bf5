#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/convergence_tools.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace sphfem
{
namespace
{
/// Max errors of one method's derivatives at one resolution; NaN where no point is interior.
struct DerivativeErrors
{
  double first_all = 0, first_interior = 0, second_all = 0, second_interior = 0;
  bool has_interior = false;
};

/// The `operator-consistency` study: how well each method's D1 and D2 differentiate a given
/// function, over all points and over the interior ones, for a list of resolutions.
class ConsistencyStudy : public Study
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_resolutions(prm, "10, 20, 40, 80, 160, 320, 640");
    declare_entry(
        prm, "Function", "sin(pi*x)", dealii::Patterns::Anything(),
        "The function f(x) the operators differentiate (muparser syntax with x, pi, L, EA, rho).");
    declare_entry(prm, "First derivative", "pi*cos(pi*x)", dealii::Patterns::Anything(),
                  "f'(x), checked against f.");
    declare_entry(prm, "Second derivative", "-pi^2*sin(pi*x)", dealii::Patterns::Anything(),
                  "f''(x), checked against f'.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    resolutions = parse_resolutions(prm);
    function = prm.get("Function");
    first_derivative = prm.get("First derivative");
    second_derivative = prm.get("Second derivative");
  }

  StudyOutput run(const RunDescription& run, RunLog& log) const override
  {
    const std::string entry = "Study operator-consistency/";
    std::unique_ptr<dealii::Function<1, double>> f, df, ddf;
    try
    {
      f = parse_expression(function, run.bar, entry + "Function");
      df = parse_expression(first_derivative, run.bar, entry + "First derivative");
      ddf = parse_expression(second_derivative, run.bar, entry + "Second derivative");
      check_derivative(*f, *df, run.bar, entry + "Function", entry + "First derivative");
      check_derivative(*df, *ddf, run.bar, entry + "First derivative", entry + "Second derivative");
    }
    catch (const InputError& error)
    {
      throw InputError(run.parameter_file + ": " + error.what());
    }

    CsvTable table({"method", "N", "h", "error_d1_max", "error_d1_interior", "error_d2_max",
                    "error_d2_interior", "rate_d1_max", "rate_d1_interior", "rate_d2_max",
                    "rate_d2_interior"});
    std::ostringstream summary;
    summary
        << "## Operator consistency\n\n"
        << "Max errors of D1 and D2 applied to f = " << function
        << ", over all points and over the interior ones (for particles, two supports from the "
           "ends; for elements, outside the end elements), and the observed rates between the two "
           "finest resolutions. Data: [consistency.csv](consistency.csv).\n\n"
        << "| method | finest N | D1 max | D1 interior | D2 max | D2 interior | rate D1 | rate D1 "
           "int. | rate D2 | "
           "rate D2 int. |\n|---|---|---|---|---|---|---|---|---|---|\n";
    GnuplotScript plot = log_log_error_plot(
        "consistency", "Second derivative of " + function + ": max error against h", "max error");
    ReferenceSlopes slopes;

    log.begin("operator-consistency", run.methods.size() * resolutions.size());
    for (const auto& configuration : run.methods)
    {
      std::vector<double> h;
      std::vector<unsigned int> n_points;
      std::vector<DerivativeErrors> errors;
      for (const unsigned int n : resolutions)
      {
        const DerivativeSample sample = for_configuration(run, configuration, [&] {
          const auto timing = log.stage("operator-consistency/" + configuration.label);
          return configuration.method->derivatives(run.bar, *f, n);
        });
        DerivativeErrors e;
        for (std::size_t i = 0; i < sample.coordinates.size(); ++i)
        {
          const dealii::Point<1> x(sample.coordinates[i]);
          const double first = std::abs(sample.first[i] - df->value(x));
          const double second = std::abs(sample.second[i] - ddf->value(x));
          e.first_all = std::max(e.first_all, first);
          e.second_all = std::max(e.second_all, second);
          if (sample.interior[i])
          {
            e.has_interior = true;
            e.first_interior = std::max(e.first_interior, first);
            e.second_interior = std::max(e.second_interior, second);
          }
        }
        if (!e.has_interior)
          e.first_interior = e.second_interior = std::numeric_limits<double>::quiet_NaN();
        h.push_back(run.bar.length / n);
        n_points.push_back(sample.coordinates.size());
        errors.push_back(e);
        std::ostringstream line;
        line << configuration.label << ", N = " << n_points.back() << ": D2 max error "
             << std::setprecision(3) << e.second_all;
        log.step_done(line.str());
      }

      const auto column = [&](double DerivativeErrors::*member) {
        std::vector<double> values;
        for (const auto& e : errors)
          values.push_back(e.*member);
        return values;
      };
      const auto d1 = column(&DerivativeErrors::first_all),
                 d1_in = column(&DerivativeErrors::first_interior),
                 d2 = column(&DerivativeErrors::second_all),
                 d2_in = column(&DerivativeErrors::second_interior);
      const auto r1 = observed_rates(h, d1), r1_in = observed_rates(h, d1_in),
                 r2 = observed_rates(h, d2), r2_in = observed_rates(h, d2_in);
      for (std::size_t k = 0; k < h.size(); ++k)
        table.new_row()
            .add(configuration.label)
            .add(n_points[k])
            .add(h[k])
            .add(d1[k])
            .add(d1_in[k])
            .add(d2[k])
            .add(d2_in[k])
            .add(r1[k])
            .add(r1_in[k])
            .add(r2[k])
            .add(r2_in[k]);
      summary << std::setprecision(3) << "| " << configuration.label << " | " << n_points.back()
              << " | " << d1.back() << " | " << d1_in.back() << " | " << d2.back() << " | "
              << d2_in.back() << " | " << std::fixed << std::setprecision(2) << r1.back() << " | "
              << r1_in.back() << " | " << r2.back() << " | " << r2_in.back() << " |\n"
              << std::defaultfloat;

      plot.curve("consistency.csv", GnuplotScript::rows_of(configuration.label, "3", "$6"),
                 "with linespoints linewidth 2", configuration.label + ", all");
      plot.curve("consistency.csv", GnuplotScript::rows_of(configuration.label, "3", "$7"),
                 "with linespoints dashtype 2", configuration.label + ", interior");
      if (configuration.method->polynomial_degree() > 0)
        slopes.add(configuration.method->polynomial_degree() - 1.0);
      slopes.anchor_at(h.front(), d2.front());
    }
    slopes.draw(plot);

    StudyOutput output;
    output.files = {{"consistency.csv", table.str()}, {plot.file_name(), plot.str()}};
    output.plots = {plot.name()};
    output.summary = summary.str();
    return output;
  }

private:
  std::vector<unsigned int> resolutions;
  std::string function, first_derivative, second_derivative;
};
} // namespace

SPHFEM_REGISTER_STUDY(ConsistencyStudy,
                      "operator-consistency",
                      "D1 and D2 of every method applied to a given function, max errors over all "
                      "and over interior points, with rates, in consistency.csv")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/eigenvalue_counts.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace sphfem
{
namespace
{
/// One point of the map: a configuration with one kernel, h / dx and boundary treatment.
struct MapPoint
{
  std::string label, kernel, treatment;
  double ratio;
  unsigned int n_unknowns = 0;
  /// Empty, or why there is no spectrum (a singular moment matrix).
  std::string refusal;
  EigenvalueCounts counts;
  /// |lambda / lambda_1 - 1| for the real eigenvalue nearest the exact lambda_1.
  double lambda_1_error = std::numeric_limits<double>::quiet_NaN();
};

/// The `stability-map` study: every particle configuration with every kernel, smoothing
/// length ratio and boundary treatment of the lists, at its own number of particles; of each,
/// the whole spectrum (dense) reduced to what an explicit integrator must know first: the
/// complex, negative-real and near-zero-energy eigenvalues, and the error of lambda_1.
template <int dim>
class StabilityMapStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Smoothing length ratios", "1.2, 1.5, 2, 2.5, 3",
                  dealii::Patterns::List(dealii::Patterns::Double(0.0)),
                  "The values of each configuration's 'Smoothing length ratio' h / dx.");
    declare_entry(prm, "Kernels", "cubic-spline",
                  dealii::Patterns::List(dealii::Patterns::Selection(kernel_names())),
                  "The values of each configuration's 'Kernel'.");
    declare_entry(prm, "Boundary treatments", "truncated, mirror",
                  dealii::Patterns::List(dealii::Patterns::Selection("truncated|mirror")),
                  "The values of each configuration's 'Boundary treatment'.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    ratios = dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(prm.get("Smoothing length ratios")));
    kernels = dealii::Utilities::split_string_list(prm.get("Kernels"));
    treatments = dealii::Utilities::split_string_list(prm.get("Boundary treatments"));
  }

  void check(const RunDescription<dim>& run) const override
  {
    for (const auto& configuration : run.methods)
    {
      const auto entries = entries_of(run, configuration.label);
      for (const std::string swept : {"Kernel", "Smoothing length ratio", "Boundary treatment"})
        if (entries.count(swept) == 0)
          throw InputError("configuration '" + configuration.label + "' (kind " +
                           configuration.kind + ") has no entry '" + swept +
                           "': the stability map sweeps the entries of particle kinds");
      const unsigned int size =
          configuration.method
              ->eigenproblem(run.domain, configuration.method->resolution(run.domain))
              .size();
      if (size > largest_dense_problem)
        throw InputError("configuration '" + configuration.label + "' has " + std::to_string(size) +
                         " unknowns; the map computes every eigenvalue "
                         "(dense), at most " +
                         std::to_string(largest_dense_problem));
    }
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    const double exact_lambda_1 = std::pow(run.domain.exact_spectrum().wavenumber(1), 2);
    std::vector<MapPoint> points;
    log.begin("stability-map",
              run.methods.size() * kernels.size() * ratios.size() * treatments.size());
    for (const auto& configuration : run.methods)
    {
      auto entries = entries_of(run, configuration.label);
      for (const std::string& kernel : kernels)
        for (const double ratio : ratios)
          for (const std::string& treatment : treatments)
          {
            const auto timing = log.stage("stability-map/" + configuration.label);
            MapPoint point;
            point.label = configuration.label;
            point.kernel = kernel;
            point.treatment = treatment;
            point.ratio = ratio;
            entries["Kernel"] = kernel;
            entries["Smoothing length ratio"] = number(ratio);
            entries["Boundary treatment"] = treatment;
            const auto method = create_method<dim>(configuration.kind, entries);
            try
            {
              const auto problem = method->eigenproblem(run.domain, method->resolution(run.domain));
              point.n_unknowns = problem.size();
              const auto eigenvalues = compute_all_eigenvalues(problem);
              point.counts = count_eigenvalues(eigenvalues, exact_lambda_1);
              double nearest = std::numeric_limits<double>::infinity();
              for (const auto& lambda : eigenvalues)
                if (EigenvalueCounts::is_real(lambda, point.counts.largest_magnitude) &&
                    std::abs(lambda.real() - exact_lambda_1) < std::abs(nearest - exact_lambda_1))
                  nearest = lambda.real();
              point.lambda_1_error = std::abs(nearest / exact_lambda_1 - 1.0);
            }
            catch (const InputError& singular)
            {
              point.refusal = singular.what();
            }
            log.step_done(progress_line(point));
            points.push_back(point);
          }
    }
    return render(points);
  }

private:
  /// The entries of `subsection Method <label>` as the run used them, Kind excluded.
  static std::map<std::string, std::string> entries_of(const RunDescription<dim>& run,
                                                       const std::string& label)
  {
    const auto parameters = nlohmann::json::parse(run.parameters_json);
    std::map<std::string, std::string> entries;
    for (const auto& [name, entry] : parameters.at("Method " + label).items())
      if (name != "Kind" && entry.is_object() && entry.contains("value"))
        entries[name] = entry.at("value").template get<std::string>();
    return entries;
  }

  static std::string number(const double value)
  {
    std::ostringstream text;
    text << value;
    return text.str();
  }

  static std::string progress_line(const MapPoint& point)
  {
    std::ostringstream line;
    line << point.label << ", " << point.kernel << ", h = " << point.ratio << " dx, "
         << point.treatment << ": ";
    if (!point.refusal.empty())
      line << "moment matrix singular";
    else
      line << point.counts.negative_real << " with Re(lambda) < 0, " << point.counts.complex
           << " complex, " << point.counts.near_zero << " near-zero, lambda_1 error "
           << std::setprecision(3) << point.lambda_1_error;
    return line.str();
  }

  StudyOutput render(const std::vector<MapPoint>& points) const
  {
    CsvTable table({"method", "kernel", "h_over_dx", "boundary", "N", "complex", "negative_real",
                    "near_zero", "lambda_1_error"});
    for (const MapPoint& point : points)
    {
      table.new_row().add(point.label).add(point.kernel).add(point.ratio).add(point.treatment);
      if (point.refusal.empty())
        table.add(point.n_unknowns)
            .add(point.counts.complex)
            .add(point.counts.negative_real)
            .add(point.counts.near_zero)
            .add(point.lambda_1_error);
      else
        for (unsigned int column = 0; column < 5; ++column)
          table.add(std::string("singular"));
    }

    std::ostringstream summary;
    summary << "## Stability map\n\n"
            << "Per configuration, kernel, h / dx and boundary treatment: negative-real / "
               "complex / near-zero eigenvalues of -lap_h, and |lambda_1,h / lambda_1 - 1| (the "
               "real eigenvalue nearest the exact lambda_1); 'singular': a moment matrix cannot "
               "be solved. Data: [stability-map.csv](stability-map.csv).\n\n";
    summary << "| method | kernel | boundary |";
    for (const double ratio : ratios)
      summary << " h = " << ratio << " dx |";
    summary << "\n|---|---|---|";
    for (std::size_t r = 0; r < ratios.size(); ++r)
      summary << "---|";
    summary << "\n";
    for (std::size_t start = 0; start < points.size(); start += ratios.size() * treatments.size())
      for (std::size_t t = 0; t < treatments.size(); ++t)
      {
        const MapPoint& first = points[start + t];
        summary << "| " << first.label << " | " << first.kernel << " | " << first.treatment << " |";
        for (std::size_t r = 0; r < ratios.size(); ++r)
        {
          const MapPoint& point = points[start + r * treatments.size() + t];
          if (!point.refusal.empty())
            summary << " singular |";
          else
            summary << " " << point.counts.negative_real << " / " << point.counts.complex << " / "
                    << point.counts.near_zero << " / " << std::setprecision(2)
                    << point.lambda_1_error << " |";
        }
        summary << "\n";
      }

    StudyOutput output;
    output.files = {{"stability-map.csv", table.str()}};
    output.summary = summary.str();
    return output;
  }

  static constexpr unsigned int largest_dense_problem = 2500;

  std::vector<double> ratios;
  std::vector<std::string> kernels, treatments;
};
} // namespace

SPHFEM_REGISTER_STUDY(StabilityMapStudy,
                      "stability-map",
                      "the complex, negative and near-zero eigenvalues and the error of lambda_1 "
                      "of every particle configuration for lists of kernels, smoothing length "
                      "ratios and boundary treatments")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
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
#include <sphfem/studies/parallel_tasks.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

namespace sphfem
{
namespace
{
/// A uniform pre-stress of the map: sigma_0 = ratio E e_x e_x (uniaxial) or ratio E I
/// (hydrostatic).
struct PrestressPoint
{
  std::string state;
  double ratio;
};

/// One point of the map: a configuration with one kernel, h / dx, boundary treatment and
/// pre-stress.
struct MapPoint
{
  std::string label, kernel, treatment;
  double ratio;
  PrestressPoint prestress;
  /// Swegle, Hicks and Attaway's prediction for the updated-Lagrangian sum form: unstable
  /// where sigma_0 W'' > 0 at the nearest neighbours (along x).
  bool swegle_unstable = false;
  unsigned int n_unknowns = 0;
  /// Empty, or why there is no spectrum (a singular moment matrix).
  std::string refusal;
  EigenvalueCounts counts;
  /// |lambda / lambda_1 - 1| for the real eigenvalue nearest the exact lambda_1.
  double lambda_1_error = std::numeric_limits<double>::quiet_NaN();
  /// The lowest real part, the rigid modes set apart, over the exact lambda_1: negative
  /// where the linearisation grows.
  double lowest_over_exact = std::numeric_limits<double>::quiet_NaN();
};

/// The entries of a particle configuration the map tabulates; a sweep of them (Kernel first,
/// then Smoothing length ratio, then Boundary treatment) makes the map's grid.
const std::array<std::string, 3> tabulated_entries = {
    {"Kernel", "Smoothing length ratio", "Boundary treatment"}};

/// The `stability-map` study: every particle configuration (swept over its kernel, smoothing
/// length ratio and boundary treatment, typically), and with pre-stresses each about every one
/// of them; of each, the whole spectrum (dense) reduced to what an explicit integrator must
/// know first: the complex, negative-real and near-zero-energy eigenvalues, and the error of
/// lambda_1. Rows are labelled by the configuration's label in `Methods`, beside its kernel,
/// h / dx and boundary treatment.
template <int dim>
class StabilityMapStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Pre-stresses", "", dealii::Patterns::List(dealii::Patterns::Double()),
                  "With 'Equation = elasticity': sigma_0 / E of the uniform pre-stresses the "
                  "spectra are linearised about (each configuration's 'Lagrangian form'), "
                  "replacing the equation's 'Pre-stress'; empty: the equation's own. The map "
                  "then gives Swegle's prediction beside each count (formulas section 14).");
    declare_entry(prm, "Pre-stress states", "uniaxial",
                  dealii::Patterns::List(dealii::Patterns::Selection("uniaxial|hydrostatic")),
                  "How each value of 'Pre-stresses' loads the body: uniaxial, sigma_0 = value "
                  "E e_x e_x; hydrostatic, sigma_0 = value E I.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    prestresses.clear();
    for (const std::string& state :
         dealii::Utilities::split_string_list(prm.get("Pre-stress states")))
      for (const double value : dealii::Utilities::string_to_double(
               dealii::Utilities::split_string_list(prm.get("Pre-stresses"))))
        prestresses.push_back({state, value});
  }

  bool takes_prestress() const override { return true; }

  void check(const RunDescription<dim>& run) const override
  {
    for (const PrestressPoint& prestress : prestresses)
    {
      const Domain<dim> stressed = prestressed_domain(run.domain, prestress);
      stressed.equation->check(stressed);
      for (const auto& configuration : run.methods)
        if (!configuration.method->takes_prestress())
          throw InputError("entry 'Pre-stresses': configuration '" + configuration.label +
                           "' (kind " + configuration.kind +
                           ") has no linearisation about a pre-stress");
    }
    std::set<std::string> sized;
    const auto parameters = nlohmann::json::parse(run.parameters_json);
    for (const auto& configuration : run.methods)
    {
      const auto entries = entries_of(parameters, configuration);
      for (const std::string& entry : tabulated_entries)
        if (entries.count(entry) == 0)
          throw InputError("configuration '" + configuration.label + "' (kind " +
                           configuration.kind + ") has no entry '" + entry +
                           "': the stability map tabulates the entries of particle kinds");
      // A row is named by its label in Methods and the tabulated entries: a sweep of another
      // entry would give rows of the same name.
      for (const auto& [entry, value] : configuration.swept)
        if (std::find(tabulated_entries.begin(), tabulated_entries.end(), entry) ==
            tabulated_entries.end())
          throw InputError("configuration '" + configuration.label + "' sweeps '" + entry +
                           "': the stability map tabulates sweeps of 'Kernel', 'Smoothing "
                           "length ratio' and 'Boundary treatment' only; give each value of '" +
                           entry + "' a subsection of its own");
      // Kernel, h / dx and boundary treatment leave the unknowns as they are: one
      // configuration of each label is assembled to count them.
      if (sized.count(configuration.base_label))
        continue;
      unsigned int size = 0;
      try
      {
        size = configuration.method
                   ->eigenproblem(run.domain, configuration.method->resolution(run.domain))
                   .size();
      }
      catch (const InputError&)
      {
        // A singular moment matrix: a point of the map ('singular'), not a refusal.
        continue;
      }
      sized.insert(configuration.base_label);
      if (size > largest_dense_problem)
        throw InputError("configuration '" + configuration.label + "' has " + std::to_string(size) +
                         " unknowns; the map computes every eigenvalue "
                         "(dense), at most " +
                         std::to_string(largest_dense_problem));
    }
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    // Without 'Pre-stresses' one point per configuration: the domain as it is. Each state's
    // domain, with its exact spectrum, made once for every configuration.
    const std::vector<PrestressPoint> states =
        prestresses.empty() ? std::vector<PrestressPoint>{{"", 0.0}} : prestresses;
    std::vector<Domain<dim>> domains;
    for (const PrestressPoint& prestress : states)
      domains.push_back(prestresses.empty() ? run.domain
                                            : prestressed_domain(run.domain, prestress));
    // The exact lambda_1 of each state, here: the exact spectrum extends its caches as it is
    // queried, and the configurations may be computed side by side.
    std::vector<double> exact_lambda_1;
    std::vector<unsigned int> n_rigid;
    for (const Domain<dim>& domain : domains)
    {
      exact_lambda_1.push_back(std::pow(domain.exact_spectrum().wavenumber(1), 2));
      n_rigid.push_back(domain.n_rigid_modes());
    }
    const ParallelPlan plan =
        announced_plan(run, log, "stability-map", run.methods.size() * states.size());
    const auto parameters = nlohmann::json::parse(run.parameters_json);
    using Points = std::vector<MapPoint>;
    const std::vector<Points> by_configuration = records_of_configurations<Points>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          const auto& configuration = run.methods[c];
          const auto entries = entries_of(parameters, configuration);
          const std::string& kernel = entries.at("Kernel");
          const double ratio = std::stod(entries.at("Smoothing length ratio"));
          const auto& method = configuration.method;
          // W'' at the nearest neighbours, distance dx, q = 1 / ratio, for Swegle's prediction.
          const double nearest_second_derivative =
              create_kernel(kernel, dim)->second_derivative(1.0, ratio);
          Points points;
          for (std::size_t state = 0; state < states.size(); ++state)
          {
            const auto timing = log.stage("stability-map/" + configuration.label);
            const PrestressPoint& prestress = states[state];
            const Domain<dim>& domain = domains[state];
            MapPoint point;
            point.label = configuration.base_label;
            point.kernel = kernel;
            point.treatment = entries.at("Boundary treatment");
            point.ratio = ratio;
            point.prestress = prestress;
            // sigma_0 xx W'' (hydrostatic and uniaxial alike load it by value E).
            point.swegle_unstable = prestress.ratio * nearest_second_derivative > 0.0;
            try
            {
              const auto problem = method->eigenproblem(domain, method->resolution(domain));
              point.n_unknowns = problem.size();
              const auto eigenvalues = compute_all_eigenvalues(problem);
              point.counts = count_eigenvalues(eigenvalues, exact_lambda_1[state]);
              double nearest = std::numeric_limits<double>::infinity();
              for (const auto& lambda : eigenvalues)
                if (EigenvalueCounts::is_real(lambda, point.counts.largest_magnitude) &&
                    std::abs(lambda.real() - exact_lambda_1[state]) <
                        std::abs(nearest - exact_lambda_1[state]))
                  nearest = lambda.real();
              point.lambda_1_error = std::abs(nearest / exact_lambda_1[state] - 1.0);
              // The rigid modes are the zeros nearest zero.
              std::vector<std::complex<double>> by_magnitude(eigenvalues.begin(),
                                                             eigenvalues.end());
              std::sort(by_magnitude.begin(), by_magnitude.end(),
                        [](const auto& a, const auto& b) { return std::abs(a) < std::abs(b); });
              double lowest = std::numeric_limits<double>::infinity();
              for (std::size_t i = n_rigid[state]; i < by_magnitude.size(); ++i)
                lowest = std::min(lowest, by_magnitude[i].real());
              point.lowest_over_exact = lowest / exact_lambda_1[state];
            }
            catch (const InputError& singular)
            {
              point.refusal = singular.what();
            }
            lines.push_back(progress_line(point));
            points.push_back(point);
          }
          return points;
        });
    std::vector<MapPoint> points;
    for (const auto& of_configuration : by_configuration)
      points.insert(points.end(), of_configuration.begin(), of_configuration.end());
    return render(points);
  }

private:
  /// `domain` with its equation pre-stressed as `prestress` says.
  static Domain<dim> prestressed_domain(const Domain<dim>& domain, const PrestressPoint& prestress)
  {
    const auto constants = domain.equation->expression_constants();
    if (!constants.count("E"))
      throw InputError("entry 'Pre-stresses': 'Equation = " + domain.equation->name() +
                       "' has no stress to load");
    const double value = prestress.ratio * constants.at("E");
    std::array<std::array<double, 3>, 3> stress{};
    for (unsigned int d = 0; d < dim; ++d)
      stress[d][d] = prestress.state == "hydrostatic" || d == 0 ? value : 0.0;
    Domain<dim> stressed = domain;
    stressed.equation = domain.equation->with_prestress(stress);
    return stressed;
  }

  /// The entries of the configuration as the run used them (those of its subsection in
  /// `parameters`, the run's parameters as JSON, with the values its sweep sets), Kind and
  /// Sweep excluded.
  static std::map<std::string, std::string>
  entries_of(const nlohmann::json& parameters, const MethodConfiguration<dim>& configuration)
  {
    std::map<std::string, std::string> entries;
    for (const auto& [name, entry] : parameters.at("Method " + configuration.base_label).items())
      if (name != "Kind" && name != "Sweep" && entry.is_object() && entry.contains("value"))
        entries[name] = entry.at("value").template get<std::string>();
    for (const auto& [name, value] : configuration.swept)
      entries[name] = value;
    return entries;
  }

  static std::string progress_line(const MapPoint& point)
  {
    std::ostringstream line;
    line << point.label << ", " << point.kernel << ", h = " << point.ratio << " dx, "
         << point.treatment;
    if (!point.prestress.state.empty())
      line << ", " << point.prestress.state << " sigma_0 / E = " << point.prestress.ratio;
    line << ": ";
    if (!point.refusal.empty())
      line << "moment matrix singular";
    else
      line << point.counts.negative_real << " with Re(lambda) < 0, " << point.counts.complex
           << " complex, " << point.counts.near_zero << " near-zero, lambda_1 error "
           << std::setprecision(3) << point.lambda_1_error;
    return line.str();
  }

  /// The distinct values of `field` over the points, in order of first appearance.
  template <typename Value, typename Field>
  static std::vector<Value> distinct(const std::vector<MapPoint>& points, const Field& field)
  {
    std::vector<Value> values;
    for (const MapPoint& point : points)
      if (std::find(values.begin(), values.end(), field(point)) == values.end())
        values.push_back(field(point));
    return values;
  }

  StudyOutput render(const std::vector<MapPoint>& points) const
  {
    const bool prestressed = !prestresses.empty();
    const auto ratios = distinct<double>(points, [](const MapPoint& point) { return point.ratio; });
    std::vector<std::string> columns = {"method", "kernel", "h_over_dx", "boundary"};
    if (prestressed)
      columns.insert(columns.end(), {"prestress", "sigma0_over_E"});
    columns.insert(columns.end(), {"N", "complex", "negative_real", "near_zero", "lambda_1_error"});
    if (prestressed)
      columns.insert(columns.end(), {"lowest_over_exact", "swegle_unstable"});
    CsvTable table(columns);
    for (const MapPoint& point : points)
    {
      table.new_row().add(point.label).add(point.kernel).add(point.ratio).add(point.treatment);
      if (prestressed)
        table.add(point.prestress.state).add(point.prestress.ratio);
      if (point.refusal.empty())
        table.add(point.n_unknowns)
            .add(point.counts.complex)
            .add(point.counts.negative_real)
            .add(point.counts.near_zero)
            .add(point.lambda_1_error);
      else
        for (unsigned int column = 0; column < 5; ++column)
          table.add(std::string("singular"));
      if (prestressed)
      {
        if (point.refusal.empty())
          table.add(point.lowest_over_exact);
        else
          table.add(std::string("singular"));
        table.add(point.swegle_unstable ? 1u : 0u);
      }
    }

    std::ostringstream summary;
    summary << "## Stability map\n\n"
            << "Per configuration, kernel, h / dx and boundary treatment"
            << (prestressed ? " and pre-stress" : "")
            << ": negative-real / complex / near-zero eigenvalues of the operator, and "
               "|lambda_1,h / lambda_1 - 1| (the real eigenvalue nearest the exact lambda_1"
            << (prestressed ? " of the pre-stressed body" : "")
            << "); 'singular': a moment matrix cannot be solved."
            << (prestressed ? " A '!' marks Swegle's prediction of instability, sigma_0 W'' > "
                              "0 at the nearest neighbours, which holds for the "
                              "updated-Lagrangian form."
                            : "")
            << " Data: [stability-map.csv](stability-map.csv).\n\n";
    summary << "| method | kernel | boundary |" << (prestressed ? " pre-stress |" : "");
    for (const double ratio : ratios)
      summary << " h = " << ratio << " dx |";
    summary << "\n|---|---|---|" << (prestressed ? "---|" : "");
    for (std::size_t r = 0; r < ratios.size(); ++r)
      summary << "---|";
    summary << "\n";
    // A row per configuration label, kernel, boundary treatment and pre-stress, in order of
    // first appearance; a column per h / dx, empty where the row has no point.
    const auto row_of = [](const MapPoint& point) {
      return std::make_tuple(point.label, point.kernel, point.treatment, point.prestress.state,
                             point.prestress.ratio);
    };
    for (const auto& row : distinct<decltype(row_of(points.front()))>(points, row_of))
    {
      const auto& [label, kernel, treatment, state, value] = row;
      summary << "| " << label << " | " << kernel << " | " << treatment << " |";
      if (prestressed)
        summary << " " << state << " " << value << " E |";
      for (const double ratio : ratios)
      {
        const auto point = std::find_if(points.begin(), points.end(), [&](const MapPoint& p) {
          return row_of(p) == row && p.ratio == ratio;
        });
        if (point == points.end())
          summary << " - |";
        else if (!point->refusal.empty())
          summary << " singular |";
        else
          summary << " " << point->counts.negative_real << " / " << point->counts.complex << " / "
                  << point->counts.near_zero << " / " << std::setprecision(2)
                  << point->lambda_1_error << (point->swegle_unstable ? " !" : "") << " |";
      }
      summary << "\n";
    }

    StudyOutput output;
    output.files = {{"stability-map.csv", table.str()}};
    if (prestressed)
    {
      output.files.push_back({"stability-map.gp", map_script(points)});
      output.plots.push_back("stability-map");
      summary << "\n![The map](stability-map.png)\n";
    }
    output.summary = summary.str();
    return output;
  }

  /// The pre-stressed map as gnuplot draws it: a panel per configuration and kernel, h / dx
  /// across, the pre-stresses up (uniaxial below, hydrostatic above), each square coloured by
  /// the fraction of negative eigenvalues and crossed where Swegle predicts instability.
  std::string map_script(const std::vector<MapPoint>& points) const
  {
    const auto labels =
        distinct<std::string>(points, [](const MapPoint& point) { return point.label; });
    const auto kernels =
        distinct<std::string>(points, [](const MapPoint& point) { return point.kernel; });
    const auto ratios = distinct<double>(points, [](const MapPoint& point) { return point.ratio; });
    std::vector<std::string> states;
    std::vector<double> values;
    for (const PrestressPoint& prestress : prestresses)
    {
      if (std::find(states.begin(), states.end(), prestress.state) == states.end())
        states.push_back(prestress.state);
      if (std::find(values.begin(), values.end(), prestress.ratio) == values.end())
        values.push_back(prestress.ratio);
    }
    std::ostringstream row, tics, bare_tics, xtics;
    row << std::setprecision(17) << "row(state, s) = ";
    for (std::size_t st = 0; st < states.size(); ++st)
      row << "(state eq \"" << states[st] << "\" ? " << st * (values.size() + 1) << " : ";
    row << "1/0";
    for (std::size_t st = 0; st < states.size(); ++st)
      row << ")";
    row << " + (";
    for (std::size_t v = 0; v < values.size(); ++v)
      row << "s == " << values[v] << " ? " << v << " : ";
    row << "1/0)\n";
    tics << "set ytics (";
    bare_tics << "set ytics (";
    for (std::size_t st = 0; st < states.size(); ++st)
      for (std::size_t v = 0; v < values.size(); ++v)
      {
        const std::size_t y = st * (values.size() + 1) + v;
        tics << (st + v > 0 ? ", " : "") << "\"" << states[st] << " " << values[v] << "\" " << y;
        bare_tics << (st + v > 0 ? ", " : "") << "\"\" " << y;
      }
    tics << ")\nset ylabel \"sigma_0 / E\"\n";
    bare_tics << ")\nunset ylabel\n";
    xtics << "set xtics (";
    for (std::size_t r = 0; r < ratios.size(); ++r)
      xtics << (r > 0 ? ", " : "") << ratios[r];
    xtics << ")\n";
    const std::size_t n_rows = labels.size(), n_columns = kernels.size();
    const std::string size =
        std::to_string(n_columns * 300 + 120) + "," + std::to_string(n_rows * 300 + 40);
    std::ostringstream out;
    out << "# Written by sphfem; restyle freely, then run: gnuplot stability-map.gp\n"
        << "set datafile separator comma\n"
        << "set palette defined (0 \"#f7f7f7\", 0.05 \"#fddbc7\", 0.3 \"#ef8a62\", 1 "
           "\"#b2182b\")\n"
        << "set cbrange [0:0.6]\nset cblabel \"negative eigenvalues / N\"\n"
        << "set xlabel \"h / dx\"\nunset key\n"
        << "set xrange [" << ratios.front() - 0.3 << ":" << ratios.back() + 0.3 << "]\n"
        << "set yrange [-0.7:" << states.size() * (values.size() + 1) - 1.3 << "]\n"
        << row.str() << xtics.str()
        << "mine(m, k) = strcol(\"method\") eq m && strcol(\"kernel\") eq k\n";
    const auto draw = [&](const std::string& terminal, const std::string& extension) {
      out << "\n"
          << terminal << "\nset output 'stability-map." << extension << "'\n"
          << "set multiplot layout " << n_rows << "," << n_columns
          << " title \"Negative eigenvalues of the pre-stressed spectra (x: Swegle's "
             "sigma_0 W'' > 0)\" noenhanced\n";
      for (const std::string& label : labels)
        for (const std::string& kernel : kernels)
          out << (kernel == kernels.front() ? tics.str() : bare_tics.str())
              << (kernel == kernels.back() ? "set colorbox\n" : "unset colorbox\n")
              << "set title \"" << label << ", " << kernel << "\" noenhanced\n"
              << "plot 'stability-map.csv' using (mine(\"" << label << "\", \"" << kernel
              << "\") ? column(\"h_over_dx\") : 1/0):(row(strcol(\"prestress\"), "
                 "column(\"sigma0_over_E\"))):(column(\"negative_real\") / column(\"N\")) "
                 "with points pt 5 ps 3.2 palette, \\\n"
              << "     '' using (mine(\"" << label << "\", \"" << kernel
              << "\") && column(\"swegle_unstable\") == 1 ? column(\"h_over_dx\") : 1/0):"
                 "(row(strcol(\"prestress\"), column(\"sigma0_over_E\"))) with points pt 2 "
                 "ps 1.2 lc rgb \"black\"\n";
      out << "unset multiplot\n";
    };
    draw("set terminal svg size " + size + " dynamic noenhanced font \"sans,10\"", "svg");
    draw("set terminal pngcairo size " + size + " noenhanced font \"sans,9\"", "png");
    return out.str();
  }

  static constexpr unsigned int largest_dense_problem = 2500;

  std::vector<PrestressPoint> prestresses;
};
} // namespace

SPHFEM_REGISTER_STUDY(StabilityMapStudy,
                      "stability-map",
                      "the complex, negative and near-zero eigenvalues and the error of lambda_1 "
                      "of every particle configuration, swept over its kernel, smoothing length "
                      "ratio and boundary treatment, about each pre-stress")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/gnuplot_script.h>
#include <sphfem/studies/bloch_symbol.h>
#include <sphfem/studies/parallel_tasks.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sphfem
{
namespace
{
/// The `dispersion` study: the interior symbol lambda_h(k) of every configuration (formulas
/// section 9), omega_h / omega = sqrt(lambda_h) / |k| against |k| dx in (0, pi], along the
/// lattice axis and the diagonal: the dispersion and the anisotropy of the interior equations,
/// without the boundary.
template <int dim>
class DispersionStudy : public Study<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Wave numbers", "48", dealii::Patterns::Integer(2, 10000),
                  "How many |k| dx = pi j / n, j = 1..n, in each direction.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    n_wave_numbers = prm.get_integer("Wave numbers");
  }

  bool takes_prestress() const override { return true; }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    if (run.domain.n_components() > 1)
      return run_solid(run, log);
    const auto directions = wave_directions();

    CsvTable table({"method", "direction", "k_dx", "lambda_ratio", "omega_ratio"});
    std::ostringstream summary, refusals;
    summary
        << "## Dispersion\n\n"
        << "The interior equations applied to plane waves (formulas section 9): omega_h / "
           "omega = sqrt(lambda_h) / |k| at |k| dx, along the lattice axis"
        << (dim > 1 ? " and the diagonal" : "")
        << "; below 1 the waves of a method are slower than the exact ones, a negative "
           "lambda_h (no real omega_h) is marked 'neg'. Data: "
           "[dispersion.csv](dispersion.csv).\n\n"
        << "| method | direction | k dx = pi/4 | pi/2 | 3 pi/4 | pi |\n|---|---|---|---|---|---|\n";
    std::vector<GnuplotScript> plots = dispersion_plots(directions, "");

    const auto symbols = symbols_of<std::vector<double>>(
        run, log,
        [&](const MethodConfiguration<dim>& configuration, const dealii::Tensor<1, dim>& unit) {
          const auto* symbol_source =
              dynamic_cast<const InteriorSymbol<dim>*>(configuration.method.get());
          if (symbol_source == nullptr)
            throw InputError("no interior symbol");
          return symbol_source->interior_symbol(wave_vectors(unit));
        });
    for (std::size_t c = 0; c < run.methods.size(); ++c)
    {
      const auto& configuration = run.methods[c];
      for (std::size_t d = 0; d < symbols[c].of_direction.size(); ++d)
      {
        const auto& [name, unit] = directions[d];
        const std::vector<dealii::Tensor<1, dim>> k_dx = wave_vectors(unit);
        const std::vector<double>& lambda = symbols[c].of_direction[d];
        summary << "| " << configuration.label << " | " << name << " |";
        for (unsigned int j = 0; j < n_wave_numbers; ++j)
        {
          const double k = k_dx[j].norm();
          // A symbol that vanishes exactly (classical SPH's at the checkerboard) comes out as
          // round-off of either sign: not a negative one.
          const bool negative = lambda[j] < -1e-12;
          const double omega_ratio = negative ? std::numeric_limits<double>::quiet_NaN()
                                              : std::sqrt(std::max(lambda[j], 0.0)) / k;
          table.new_row()
              .add(configuration.label)
              .add(name)
              .add(k)
              .add(lambda[j] / (k * k))
              .add(omega_ratio);
          // The quarters of the range, where n is a multiple of 4; the nearest sample otherwise.
          for (unsigned int quarter = 1; quarter <= 4; ++quarter)
            if (j + 1 == std::max(1u, (quarter * n_wave_numbers + 2) / 4))
            {
              if (std::isnan(omega_ratio))
                summary << " neg |";
              else
                summary << " " << std::setprecision(4) << omega_ratio << " |";
            }
        }
        summary << "\n";
        plots[d].curve("dispersion.csv",
                       "(strcol(\"method\") eq \"" + configuration.label +
                           "\" && strcol(\"direction\") eq \"" + name +
                           "\" ? column(\"k_dx\") / pi : 1/0):(column(\"omega_ratio\"))",
                       "with lines linewidth 2", configuration.label);
      }
      if (!symbols[c].refusal.empty())
        refusals << "- " << configuration.label << ": " << symbols[c].refusal << ".\n";
    }
    if (!refusals.str().empty())
      summary << "\nWithout a single symbol:\n\n" << refusals.str();

    return output_of(table, plots, summary.str());
  }

private:
  /// A configuration's symbols along each direction, up to the first that has none.
  template <typename Symbol>
  struct Symbols
  {
    std::vector<Symbol> of_direction;
    /// Why it has none from that direction on; empty if it has them all.
    std::string refusal;
  };

  /// of_direction(configuration, unit) for every configuration and direction, configurations
  /// side by side where the plan says so; an InputError ends a configuration's directions.
  template <typename Symbol, typename OfDirection>
  std::vector<Symbols<Symbol>>
  symbols_of(const RunDescription<dim>& run, RunLog& log, const OfDirection& of_direction) const
  {
    const ParallelPlan plan = announced_plan(run, log, "dispersion", run.methods.size());
    return records_of_configurations<Symbols<Symbol>>(
        run.methods.size(), plan, log, [&](const unsigned int c, std::vector<std::string>& lines) {
          const auto& configuration = run.methods[c];
          const auto timing = log.stage("dispersion/" + configuration.label);
          Symbols<Symbol> result;
          for (const auto& [name, unit] : wave_directions())
            try
            {
              result.of_direction.push_back(of_direction(configuration, unit));
            }
            catch (const InputError& no_symbol)
            {
              result.refusal = no_symbol.what();
              break;
            }
          lines.push_back(configuration.label +
                          (result.of_direction.empty() && !result.refusal.empty()
                               ? ": " + result.refusal
                               : std::string()));
          return result;
        });
  }

  /// |k| dx = pi j / n along `unit`, j = 1..n.
  std::vector<dealii::Tensor<1, dim>> wave_vectors(const dealii::Tensor<1, dim>& unit) const
  {
    std::vector<dealii::Tensor<1, dim>> k_dx;
    for (unsigned int j = 0; j < n_wave_numbers; ++j)
      k_dx.push_back(dealii::numbers::PI * (j + 1) / n_wave_numbers * unit);
    return k_dx;
  }

  /// One plot per direction of omega_h / omega against |k| dx / pi, the exact 1 dashed;
  /// `what` qualifies the title ("of the solid ").
  static std::vector<GnuplotScript>
  dispersion_plots(const std::vector<std::pair<std::string, dealii::Tensor<1, dim>>>& directions,
                   const std::string& what)
  {
    std::vector<GnuplotScript> plots;
    for (const auto& [name, unit] : directions)
    {
      plots.emplace_back("dispersion-" + name, "Interior dispersion " + what + "along the " + name +
                                                   ": omega_h / omega against |k| dx / pi");
      plots.back()
          .set("set xlabel \"|k| dx / pi\"")
          .set("set ylabel \"omega_h / omega\"")
          .set("set xrange [0:1]")
          .set("set yrange [0:*]")
          .function("1", "with lines dashtype 2 linecolor rgb \"black\"", "exact");
    }
    return plots;
  }

  static StudyOutput output_of(const CsvTable& table,
                               const std::vector<GnuplotScript>& plots,
                               const std::string& summary)
  {
    StudyOutput output;
    output.files = {{"dispersion.csv", table.str()}};
    for (const auto& plot : plots)
    {
      output.files.push_back({plot.file_name(), plot.str()});
      output.plots.push_back(plot.name());
    }
    output.summary = summary;
    return output;
  }

  /// The plane waves' directions: the first lattice axis, and the diagonal of every axis.
  static std::vector<std::pair<std::string, dealii::Tensor<1, dim>>> wave_directions()
  {
    dealii::Tensor<1, dim> axis, diagonal;
    axis[0] = 1.0;
    for (unsigned int c = 0; c < dim; ++c)
      diagonal[c] = 1.0 / std::sqrt(static_cast<double>(dim));
    std::vector<std::pair<std::string, dealii::Tensor<1, dim>>> directions{{"axis", axis}};
    if (dim > 1)
      directions.emplace_back("diagonal", diagonal);
    return directions;
  }

  /// A solid: the P and S branches of every configuration's interior equations, from its own
  /// matrices on the periodic unit box (elastic_bloch_symbol), against the continuum's,
  /// (c_P / c_S)^2 |k|^2 and |k|^2 plus (k . sigma_0 . k) / mu of a pre-stress.
  StudyOutput run_solid(const RunDescription<dim>& run, RunLog& log) const
  {
    const auto directions = wave_directions();
    const Equation<dim>& equation = *run.domain.equation;
    const double ratio2 = std::pow(equation.longitudinal_speed_ratio(), 2);
    CsvTable table({"method", "direction", "branch", "k_dx", "lambda_ratio", "omega_ratio"});
    std::ostringstream summary, refusals;
    summary << "## Dispersion\n\n"
            << "The interior equations of the solid applied to plane waves, from each "
               "configuration's own matrices on the periodic box (formulas section 14): omega_h "
               "/ omega on the P branch (displacement along k) and the S branches, against the "
               "continuum's c_P |k| and c_S |k|"
            << (equation.prestressed() ? " with the pre-stress's (k . sigma_0 . k)" : "")
            << ", along the lattice axis and the diagonal; 'neg' marks lambda_h < 0, 'cplx' a "
               "complex pair. Data: [dispersion.csv](dispersion.csv).\n\n"
            << "| method | direction | branch | k dx = pi/4 | pi/2 | 3 pi/4 | pi |\n"
               "|---|---|---|---|---|---|---|\n";
    std::vector<GnuplotScript> plots = dispersion_plots(directions, "of the solid ");
    const auto symbols = symbols_of<BlochSymbol<dim>>(
        run, log,
        [&](const MethodConfiguration<dim>& configuration, const dealii::Tensor<1, dim>& unit) {
          return elastic_bloch_symbol(*configuration.method, run.domain, wave_vectors(unit));
        });
    for (std::size_t c = 0; c < run.methods.size(); ++c)
    {
      const auto& configuration = run.methods[c];
      for (std::size_t d = 0; d < symbols[c].of_direction.size(); ++d)
      {
        const auto& [name, unit] = directions[d];
        const std::vector<dealii::Tensor<1, dim>> k_dx = wave_vectors(unit);
        const BlochSymbol<dim>& symbol = symbols[c].of_direction[d];
        // The rows of one branch together, so that a plot's lines join them.
        std::vector<std::string> rows(dim);
        for (unsigned int b = 0; b < dim; ++b)
          for (unsigned int j = 0; j < n_wave_numbers; ++j)
          {
            const double k = k_dx[j].norm();
            double shift = 0.0;
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int c = 0; c < dim; ++c)
                shift += k_dx[j][a] * equation.prestress(a, c) * k_dx[j][c];
            const BlochBranch& branch = symbol.branches[j][b];
            const double exact = (branch.polarisation == "P" ? ratio2 : 1.0) * k * k + shift;
            const double dx2 = symbol.spacing * symbol.spacing;
            const double lambda = branch.lambda.real() * dx2;
            const bool complex = std::abs(branch.lambda.imag()) * dx2 >
                                 1e-10 * std::max(std::abs(branch.lambda) * dx2, 1.0);
            const bool negative = lambda < -1e-12;
            const double omega_ratio = negative || complex
                                           ? std::numeric_limits<double>::quiet_NaN()
                                           : std::sqrt(std::max(lambda, 0.0) / exact);
            table.new_row()
                .add(configuration.label)
                .add(name)
                .add(branch.polarisation + (b > 1 ? std::to_string(b) : std::string()))
                .add(k)
                .add(lambda / exact)
                .add(omega_ratio);
            for (unsigned int quarter = 1; quarter <= 4; ++quarter)
              if (j + 1 == std::max(1u, (quarter * n_wave_numbers + 2) / 4))
              {
                std::ostringstream cell;
                if (complex)
                  cell << " cplx |";
                else if (negative)
                  cell << " neg |";
                else
                  cell << " " << std::setprecision(4) << omega_ratio << " |";
                rows[b] += cell.str();
              }
          }
        for (unsigned int b = 0; b < dim; ++b)
        {
          const std::string branch =
              symbol.branches[0][b].polarisation + (b > 1 ? std::to_string(b) : std::string());
          summary << "| " << configuration.label << " | " << name << " | " << branch << " |"
                  << rows[b] << "\n";
          plots[d].curve(
              "dispersion.csv",
              "(strcol(\"method\") eq \"" + configuration.label +
                  "\" && strcol(\"direction\") eq \"" + name + "\" && strcol(\"branch\") eq \"" +
                  branch + "\" ? column(\"k_dx\") / pi : 1/0):(column(\"omega_ratio\"))",
              std::string("with lines linewidth 2") + (branch == "P" ? "" : " dashtype 3"),
              configuration.label + " " + branch);
        }
      }
      if (!symbols[c].refusal.empty())
        refusals << "- " << configuration.label << ": " << symbols[c].refusal << ".\n";
    }
    if (!refusals.str().empty())
      summary << "\nWithout Bloch waves:\n\n" << refusals.str();
    return output_of(table, plots, summary.str());
  }

  unsigned int n_wave_numbers = 48;
};
} // namespace

SPHFEM_REGISTER_STUDY(DispersionStudy,
                      "dispersion",
                      "omega_h / omega of the interior equations of every configuration against "
                      "|k| dx, along the lattice axis and the diagonal (the Fourier symbol)")
} // namespace sphfem

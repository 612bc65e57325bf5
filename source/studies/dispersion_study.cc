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

  void check(const RunDescription<dim>& run) const override
  {
    // The symbols are the scalar Laplacians'; a solid's P and S branches are the spectra of the
    // periodic and roller boxes (formulas section 14), not drawn here yet.
    if (run.domain.n_components() > 1)
      throw InputError("the dispersion study draws the scalar wave equation's interior "
                       "symbols, and 'Equation = " +
                       run.domain.equation->name() +
                       "' is a solid; a periodic box's spectrum gives its P and S branches");
  }

  StudyOutput run(const RunDescription<dim>& run, RunLog& log) const override
  {
    const double pi = dealii::numbers::PI;
    // The plane waves' directions: the first lattice axis, and the diagonal of every axis.
    dealii::Tensor<1, dim> axis, diagonal;
    axis[0] = 1.0;
    for (unsigned int c = 0; c < dim; ++c)
      diagonal[c] = 1.0 / std::sqrt(static_cast<double>(dim));
    std::vector<std::pair<std::string, dealii::Tensor<1, dim>>> directions{{"axis", axis}};
    if (dim > 1)
      directions.emplace_back("diagonal", diagonal);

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
    std::vector<GnuplotScript> plots;
    for (const auto& [name, unit] : directions)
    {
      plots.emplace_back("dispersion-" + name, "Interior dispersion along the " + name +
                                                   ": omega_h / omega against |k| dx / pi");
      plots.back()
          .set("set xlabel \"|k| dx / pi\"")
          .set("set ylabel \"omega_h / omega\"")
          .set("set xrange [0:1]")
          .set("set yrange [0:*]")
          .function("1", "with lines dashtype 2 linecolor rgb \"black\"", "exact");
    }

    log.begin("dispersion", run.methods.size());
    for (const auto& configuration : run.methods)
    {
      const auto timing = log.stage("dispersion/" + configuration.label);
      const auto* symbol_source =
          dynamic_cast<const InteriorSymbol<dim>*>(configuration.method.get());
      if (symbol_source == nullptr)
      {
        refusals << "- " << configuration.label << ": no interior symbol.\n";
        log.step_done(configuration.label + ": no interior symbol");
        continue;
      }
      for (std::size_t d = 0; d < directions.size(); ++d)
      {
        const auto& [name, unit] = directions[d];
        std::vector<dealii::Tensor<1, dim>> k_dx;
        for (unsigned int j = 0; j < n_wave_numbers; ++j)
          k_dx.push_back(pi * (j + 1) / n_wave_numbers * unit);
        std::vector<double> lambda;
        try
        {
          lambda = symbol_source->interior_symbol(k_dx);
        }
        catch (const InputError& no_symbol)
        {
          refusals << "- " << configuration.label << ": " << no_symbol.what() << ".\n";
          break;
        }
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
      log.step_done(configuration.label);
    }
    if (!refusals.str().empty())
      summary << "\nWithout a single symbol:\n\n" << refusals.str();

    StudyOutput output;
    output.files = {{"dispersion.csv", table.str()}};
    for (const auto& plot : plots)
    {
      output.files.push_back({plot.file_name(), plot.str()});
      output.plots.push_back(plot.name());
    }
    output.summary = summary.str();
    return output;
  }

private:
  unsigned int n_wave_numbers = 48;
};
} // namespace

SPHFEM_REGISTER_STUDY(DispersionStudy,
                      "dispersion",
                      "omega_h / omega of the interior equations of every configuration against "
                      "|k| dx, along the lattice axis and the diagonal (the Fourier symbol)")
} // namespace sphfem

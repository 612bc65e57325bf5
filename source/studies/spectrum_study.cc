#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/study.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <sstream>

namespace sphfem
{
namespace
{
/// The `spectrum` study: omega_h / omega_n of every mode of every method on the same bar,
/// written to spectrum.csv (the contract other tools read).
class SpectrumStudy : public Study
{
public:
  static void declare_parameters(dealii::ParameterHandler&) {}

  void parse_parameters(dealii::ParameterHandler&) override {}

  std::vector<ResultFile> run(const RunDescription& run, RunLog& log) const override
  {
    CsvTable table({"method", "n", "N", "n_over_N", "omega_ratio", "lambda_re", "lambda_im"});
    for (const auto& configuration : run.methods)
    {
      const std::string stage = "spectrum/" + configuration.label;
      const std::vector<std::complex<double>> eigenvalues =
          for_configuration(run, configuration, [&] {
            DiscreteProblem problem = [&] {
              const auto timing = log.stage(stage + "/assemble");
              return configuration.method->eigenproblem(run.bar,
                                                        configuration.method->resolution());
            }();
            const auto timing = log.stage(stage + "/eigenvalues");
            return compute_all_eigenvalues(problem);
          });
      const FrequencyRatioSpectrum spectrum = frequency_ratio_spectrum(run.bar, eigenvalues);

      const unsigned int N = spectrum.n_modes();
      double lowest = 0.0, highest = 0.0;
      unsigned int complex_pairs = 0, negative_real = 0;
      for (const SpectrumMode& mode : spectrum.modes)
      {
        table.new_row()
            .add(configuration.label)
            .add(mode.n)
            .add(N)
            .add(double(mode.n) / N)
            .add(mode.omega_ratio)
            .add(mode.lambda.real())
            .add(mode.lambda.imag());
        // Conjugate pairs come in twos; LAPACK leaves real eigenvalues exactly real.
        if (mode.lambda.imag() > 0.0)
          ++complex_pairs;
        if (mode.lambda.real() < 0.0)
          ++negative_real;
        lowest = mode.n == 1 ? mode.omega_ratio : std::min(lowest, mode.omega_ratio);
        highest = mode.n == 1 ? mode.omega_ratio : std::max(highest, mode.omega_ratio);
      }

      std::ostringstream line;
      line << "spectrum  " << configuration.label << " (" << configuration.method->description()
           << "): " << N << " modes, omega_h/omega from " << lowest << " to " << highest << ", "
           << complex_pairs << " complex pairs, " << negative_real << " with Re(lambda) < 0";
      if (spectrum.has_rigid_mode)
        line << "; rigid-body mode lambda = " << spectrum.rigid_mode_lambda.real() << " skipped";
      log.message(line.str());
    }
    return {{"spectrum.csv", table.str()}};
  }
};
} // namespace

SPHFEM_REGISTER_STUDY(SpectrumStudy,
                      "spectrum",
                      "omega_h/omega for every mode of every method, in spectrum.csv")
} // namespace sphfem

#include "run_helpers.h"

#include <cmath>

namespace sphfem::testing
{
namespace
{
class TransientRun : public RunTest
{
protected:
  /// The summary row of configuration `method` integrated by `scheme`.
  static const std::map<std::string, std::string>&
  summary_row(const Csv& summary, const std::string& method, const std::string& scheme)
  {
    for (const auto& row : summary.rows)
      if (row.at("method") == method && row.at("scheme") == scheme)
        return row;
    ADD_FAILURE() << "no row for " << method << ", " << scheme;
    static const std::map<std::string, std::string> none;
    return none;
  }

  /// Runs a fixed-free bar's step load with the transient entries `study` and the method
  /// subsections `methods` (labels in `labels`); returns transient-summary.csv.
  Csv run_step_load(const std::string& labels, const std::string& study, const std::string& methods)
  {
    const std::string directory = "results-" + std::to_string(++runs);
    write_text(work / "step.prm", "set Output directory = " + directory +
                                      "\nset Study = transient\n"
                                      "set Methods = " +
                                      labels +
                                      "\nsubsection Bar\n  set Right end = free\nend\n"
                                      "subsection Study transient\n" +
                                      study + "end\n" + methods);
    const RunResult result = sphfem("-q step.prm");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return read_csv(work / directory / "transient-summary.csv");
  }

  unsigned int runs = 0;
};

/// d'Alembert's step load on the fixed-free bar, L = c = 1 (formulas section 10).
double step_load(const double g, const double x, const double t)
{
  double u = 0.0;
  for (unsigned int k = 0; 2.0 * k < t; ++k)
    u += (k % 2 == 0 ? 1.0 : -1.0) *
         (std::max(t - 2.0 * k - (1.0 - x), 0.0) - std::max(t - 2.0 * k - (1.0 + x), 0.0));
  return g * u;
}

TEST_F(TransientRun, ImpactBarAsShippedKeepsTheElementsEnergyAndStopsClassicalSph)
{
  const fs::path output = run_parameter_file("impact-bar");
  const Csv summary = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(summary.rows.size(), 12u);
  for (const std::string fem : {"fem-p1-lumped", "fem-p1"})
  {
    // Newmark's average acceleration conserves the energy with a constant load.
    EXPECT_LT(std::stod(summary_row(summary, fem, "average-acceleration").at("energy_drift")),
              1e-12)
        << fem;
    EXPECT_EQ(summary_row(summary, fem, "central-difference").at("stable"), "1") << fem;
  }
  // Classical SPH on a fixed-free bar has negative eigenvalues: no time step is stable, and the
  // run is stopped, its errors not reported.
  for (const std::string scheme : {"central-difference", "average-acceleration"})
  {
    const auto& row = summary_row(summary, "sph-classical", scheme);
    EXPECT_EQ(row.at("stable"), "0");
    EXPECT_EQ(row.at("error_max"), "nan");
  }
  // The corrected projection follows the wave far better than Brookshaw's first-order
  // boundary rows.
  EXPECT_LT(
      5.0 * std::stod(summary_row(summary, "mfpm-corrected", "central-difference").at("error_max")),
      std::stod(summary_row(summary, "sph-brookshaw", "central-difference").at("error_max")));

  // Every recorded value is finite, and the exact column is d'Alembert's at the recorded x.
  const Csv history = read_csv(output / "transient.csv");
  ASSERT_GT(history.rows.size(), 1000u);
  for (std::size_t r = 0; r < history.rows.size(); ++r)
  {
    ASSERT_TRUE(std::isfinite(history.number(r, "u")) && std::isfinite(history.number(r, "v")))
        << "row " << r;
    EXPECT_NEAR(history.number(r, "u_exact"),
                step_load(0.01, history.number(r, "x"), history.number(r, "t")), 1e-15)
        << "row " << r;
  }
}

TEST_F(TransientRun, StabilityLimitIsTheSpectrumsDtCrit)
{
  // Formulas section 10: central differences are stable iff omega_h dt <= 2 for every mode, so a
  // real positive spectrum is stable at 0.99 dt_crit (for at least 1e5 steps) and not at 1.01;
  // a spectrum with negative or complex eigenvalues is stable at no time step.
  const fs::path output = run_parameter_file("stability-limit");
  const Csv spectrum = read_csv(output / "spectrum-summary.csv");
  const Csv transient = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(transient.rows.size(), 2 * spectrum.rows.size());
  unsigned int real_spectra = 0, other_spectra = 0;
  for (std::size_t c = 0; c < spectrum.rows.size(); ++c)
  {
    const std::string method = spectrum.rows[c].at("method");
    const bool real_positive = spectrum.number(c, "complex") == 0 &&
                               spectrum.number(c, "negative_real") == 0 &&
                               spectrum.number(c, "near_zero") == 0;
    const auto& below = transient.rows.at(2 * c);
    const auto& above = transient.rows.at(2 * c + 1);
    ASSERT_EQ(below.at("method"), method);
    ASSERT_EQ(above.at("method"), method);
    // The same dt_crit as the spectrum study's.
    EXPECT_NEAR(std::stod(below.at("dt_crit")) / spectrum.number(c, "dt_crit"), 1.0, 1e-9)
        << method;
    EXPECT_NEAR(std::stod(below.at("dt")) / std::stod(below.at("dt_crit")), 0.99, 1e-12);
    EXPECT_EQ(above.at("stable"), "0") << method;
    if (real_positive)
    {
      EXPECT_EQ(below.at("stable"), "1") << method;
      EXPECT_GE(std::stod(below.at("steps")), 1e5) << method;
      ++real_spectra;
    }
    else
    {
      EXPECT_EQ(below.at("stable"), "0") << method;
      ++other_spectra;
    }
  }
  // Both kinds of finding are there: the elements and four particle kinds; classical SPH, FPM,
  // RKPM and the corrected projection (complex pairs on the fixed-free bar).
  EXPECT_GE(real_spectra, 5u);
  EXPECT_GE(other_spectra, 3u);
}

TEST_F(TransientRun, StandingWaveKeepsThePeriodEachSchemePredicts)
{
  // A discrete mode released from rest oscillates with the phase theta per step: 2 arcsin(w dt/2)
  // for central differences (a shorter period than 2 pi / w), 2 arctan(w dt/2) for the average
  // acceleration scheme (a longer one); the zero crossings give that period (formulas
  // section 10).
  const fs::path output = run_parameter_file("standing-wave");
  const Csv summary = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(summary.rows.size(), 12u);
  const double pi = std::acos(-1.0);
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
  {
    const std::string name = summary.rows[r].at("method") + ", " + summary.rows[r].at("scheme");
    ASSERT_EQ(summary.rows[r].at("stable"), "1") << name;
    const double omega = summary.number(r, "omega_h"), dt = summary.number(r, "dt");
    const bool explicit_scheme = summary.rows[r].at("scheme") == "central-difference";
    const double theta =
        explicit_scheme ? 2.0 * std::asin(omega * dt / 2.0) : 2.0 * std::atan(omega * dt / 2.0);
    EXPECT_NEAR(summary.number(r, "period_predicted") / (2.0 * pi * dt / theta), 1.0, 1e-12)
        << name;
    EXPECT_NEAR(summary.number(r, "period_measured") / summary.number(r, "period_predicted"), 1.0,
                1e-5)
        << name;
    if (explicit_scheme)
      EXPECT_LT(summary.number(r, "period_predicted"), 2.0 * pi / omega) << name;
    else
      EXPECT_GT(summary.number(r, "period_predicted"), 2.0 * pi / omega) << name;
  }
}

TEST_F(TransientRun, LumpedLinearElementsAtCourantOneAreExact)
{
  // dt = dx: the end displacement is the triangle wave to round-off (formulas section 10).
  const Csv summary = run_step_load(
      "fem",
      "  set Time step unit = absolute\n  set Time step = 0.02\n  set Stations = 1; 0.5; 0.26\n",
      "subsection Method fem\n  set Kind = fem\n  set Mass matrix = lumped\n"
      "  set Number of elements = 50\nend\n");
  EXPECT_EQ(summary.number(0, "steps"), 400);
  EXPECT_LT(summary.number(0, "error_max"), 1e-12);
}

TEST_F(TransientRun, LumpedBilinearElementsCarryThePlaneWaveExactlyOnTheSquare)
{
  // The square fixed at x = 0, free elsewhere, pulled at x = 1: d'Alembert's plane wave. For a
  // field constant in y, FE_Q(1) with lumped mass and Gauss stiffness is the bar's lumped
  // element in x, so dt = dx is exact at every station here too.
  write_text(work / "square.prm",
             "set Dimension = 2\nset Output directory = results\nset Study = transient\n"
             "set Methods = fem\nsubsection Domain\n"
             "  set Boundary = left: fixed, right: free, bottom: free, top: free\nend\n"
             "subsection Study transient\n  set Time step unit = absolute\n"
             "  set Time step = 0.05\n  set Stations = 1 0.5; 0.5 0.5; 0.25 1\nend\n"
             "subsection Method fem\n  set Kind = fem\n  set Mass matrix = lumped\n"
             "  set Number of elements = 20\nend\n");
  const RunResult result = sphfem("-q square.prm");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Csv summary = read_csv(work / "results" / "transient-summary.csv");
  EXPECT_EQ(summary.number(0, "steps"), 160);
  EXPECT_LT(summary.number(0, "error_max"), 1e-12);
}

TEST_F(TransientRun, CorrectedProjectionConvergesToTheFrontAtFirstOrder)
{
  std::vector<double> errors;
  for (const unsigned int n : {26u, 51u, 101u})
    errors.push_back(run_step_load("mfpm-corrected", "",
                                   "subsection Method mfpm-corrected\n  set Kind = mfpm-corrected\n"
                                   "  set Number of particles = " +
                                       std::to_string(n) + "\nend\n")
                         .number(0, "error_l2"));
  // The front is a jump in the strain: the L2 error in time falls like dx (measured 0.92 and
  // 0.93 here, 0.97 from 101 to 201 particles).
  EXPECT_GT(std::log2(errors[0] / errors[1]), 0.8);
  EXPECT_GT(std::log2(errors[1] / errors[2]), 0.8);
}
} // namespace
} // namespace sphfem::testing

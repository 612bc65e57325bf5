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

  /// Runs the transient study with the entries `parameters` into a fresh output directory
  /// (results-<runs>); returns its transient-summary.csv.
  Csv run_transient(const std::string& parameters)
  {
    const std::string directory = "results-" + std::to_string(++runs);
    write_text(work / "transient.prm",
               parameters + "set Output directory = " + directory + "\nset Study = transient\n");
    const RunResult result = sphfem("-q transient.prm");
    EXPECT_EQ(result.exit_code, 0) << result.err;
    return read_csv(work / directory / "transient-summary.csv");
  }

  /// Runs a fixed-free bar (a step load unless `study` sets another) with the transient entries
  /// `study` and the method subsections `methods` (labels in `labels`); returns
  /// transient-summary.csv.
  Csv run_fixed_free_bar(const std::string& labels,
                         const std::string& study,
                         const std::string& methods)
  {
    return run_transient("set Methods = " + labels +
                         "\nsubsection Bar\n  set Right end = free\nend\n"
                         "subsection Study transient\n" +
                         study + "end\n" + methods);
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

/// Linear elements and linear B-splines, both with lumped mass, on `elements` elements (per
/// edge), labelled fem and spline-p1.
std::string lumped_linear_methods(const unsigned int elements)
{
  const std::string n = std::to_string(elements);
  return "subsection Method fem\n  set Kind = fem\n  set Mass matrix = lumped\n"
         "  set Number of elements = " +
         n +
         "\nend\nsubsection Method spline-p1\n  set Kind = bspline\n  set Degree = 1\n"
         "  set Mass matrix = lumped\n  set Number of elements = " +
         n + "\nend\n";
}

/// Both of lumped_linear_methods(elements) ran `steps` steps and carried the plane wave exactly.
void expect_exact_plane_wave(const Csv& summary, const double steps, const unsigned int elements)
{
  ASSERT_EQ(summary.rows.size(), 2u);
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
  {
    const std::string method = summary.rows[r].at("method");
    EXPECT_EQ(summary.number(r, "steps"), steps) << method;
    EXPECT_LT(summary.number(r, "u_error_max"), 1e-12) << method;
    EXPECT_LT(summary.number(r, "v_error_max"), 1e-12) << method;
    // The fronts cross the nodes at the steps: the strain at the cells' centres is exact too,
    // a difference quotient over dx (u's round-off, 1 / dx times over).
    EXPECT_LT(summary.number(r, "stress_error_max"), elements * 1e-13) << method;
  }
}

TEST_F(TransientRun, ImpactBarAsShippedFollowsTheFrontAndStopsClassicalSph)
{
  const fs::path output = run_parameter_file("impact-bar");
  const Csv summary = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(summary.rows.size(), 6u);
  for (const std::string fem : {"fem-p1-lumped", "fem-p1"})
    EXPECT_EQ(summary_row(summary, fem, "central-difference").at("stable"), "1") << fem;
  // Classical SPH on a fixed-free bar has negative eigenvalues: no time step is stable, and the
  // run is stopped, its errors not reported.
  const auto& classical = summary_row(summary, "sph-classical", "central-difference");
  EXPECT_EQ(classical.at("stable"), "0");
  EXPECT_EQ(classical.at("u_error_max"), "nan");
  // The corrected projection follows the wave far better than Brookshaw's first-order
  // boundary rows.
  EXPECT_LT(
      5.0 *
          std::stod(summary_row(summary, "mfpm-corrected", "central-difference").at("u_error_max")),
      std::stod(summary_row(summary, "sph-brookshaw", "central-difference").at("u_error_max")));

  // Every recorded value is finite, and the exact column is d'Alembert's at the recorded x.
  const Csv history = read_csv(output / "transient.csv");
  ASSERT_GT(history.rows.size(), 1000u);
  const double g = 0.01;
  for (std::size_t r = 0; r < history.rows.size(); ++r)
  {
    ASSERT_TRUE(std::isfinite(history.number(r, "u")) && std::isfinite(history.number(r, "v")) &&
                std::isfinite(history.number(r, "stress")))
        << "row " << r;
    EXPECT_NEAR(history.number(r, "u_exact"),
                step_load(g, history.number(r, "x"), history.number(r, "t")), 1e-15)
        << "row " << r;
    // At the fixed end (station 3) the stress is 0 or doubled, 2 sigma_0, and half that at the
    // instants a front arrives or leaves.
    if (history.rows[r].at("station") == "3")
    {
      const double exact = history.number(r, "stress_exact") / g;
      EXPECT_TRUE(exact == 0.0 || std::abs(exact - 2.0) < 1e-14 || std::abs(exact - 1.0) < 1e-14)
          << "row " << r << ": " << exact;
    }
  }
  // The stress rings behind every front and overshoots the doubled stress at the fixed end; the
  // front spreads over several spacings.
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
    if (summary.rows[r].at("stable") == "1")
    {
      const std::string name = summary.rows[r].at("method") + ", " + summary.rows[r].at("scheme");
      EXPECT_GT(summary.number(r, "stress_overshoot"), 0.15) << name;
      EXPECT_LT(summary.number(r, "stress_overshoot"), 0.35) << name;
      EXPECT_GT(summary.number(r, "front_width"), 2.0) << name;
      EXPECT_LT(summary.number(r, "front_width"), 20.0) << name;
    }
  // Consistent mass rings ahead of the front (its short waves are fast), lumped mass behind it:
  // the rise from 10% to 90% spreads several times wider.
  EXPECT_GT(
      std::stod(summary_row(summary, "fem-p1", "central-difference").at("front_width")),
      3.0 *
          std::stod(summary_row(summary, "fem-p1-lumped", "central-difference").at("front_width")));

  // The x-t diagram: one block of transient-field.csv per run (gnuplot's index), each instant
  // a scan of every strain point along the bar.
  const std::string field = read_text(output / "transient-field.csv");
  std::size_t blocks = 0;
  for (std::size_t at = field.find("\n\n\n"); at != std::string::npos;
       at = field.find("\n\n\n", at + 3))
    ++blocks;
  EXPECT_EQ(blocks, summary.rows.size());
  const std::string script = read_text(output / "transient-xt.gp");
  EXPECT_NE(script.find("index 5 using"), std::string::npos);
  EXPECT_TRUE(fs::exists(output / "transient-xt.png"));
  EXPECT_TRUE(fs::exists(output / "transient-stress.png"));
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
  // The spectrum study's mode 3 of each configuration, the one released.
  const Csv spectrum = read_csv(output / "spectrum.csv");
  std::map<std::string, double> omega_of_mode_3;
  for (std::size_t r = 0; r < spectrum.rows.size(); ++r)
    if (spectrum.rows[r].at("n") == "3")
      omega_of_mode_3[spectrum.rows[r].at("method")] = std::sqrt(spectrum.number(r, "lambda_re"));
  const double pi = std::acos(-1.0);
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
  {
    const std::string name = summary.rows[r].at("method") + ", " + summary.rows[r].at("scheme");
    ASSERT_EQ(summary.rows[r].at("stable"), "1") << name;
    const double omega = summary.number(r, "omega_h"), dt = summary.number(r, "dt");
    EXPECT_NEAR(omega / omega_of_mode_3.at(summary.rows[r].at("method")), 1.0, 1e-12) << name;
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

TEST_F(TransientRun, AverageAccelerationKeepsTheElementsEnergyUnderTheStepLoad)
{
  // Newmark's average acceleration conserves 1/2 v^T B v + 1/2 u^T A u - f^T u with a constant
  // load, whatever the time step (formulas section 10).
  const Csv summary = run_fixed_free_bar(
      "fem-p1-lumped, fem-p1",
      "  set Time integration = average-acceleration\n  set Time step = 0.5, 4\n",
      "subsection Method fem-p1-lumped\n  set Kind = fem\n  set Mass matrix = lumped\n"
      "  set Number of elements = 50\nend\nsubsection Method fem-p1\n  set Kind = fem\n"
      "  set Number of elements = 50\nend\n");
  ASSERT_EQ(summary.rows.size(), 4u);
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
    EXPECT_LT(summary.number(r, "energy_drift"), 1e-12)
        << summary.rows[r].at("method") << " at " << summary.rows[r].at("dt");
}

TEST_F(TransientRun, ModeWhoseEigenvalueIsNotRealIsReportedNotRun)
{
  // Classical SPH's lowest eigenvalues on the fixed-free bar are negative: its mode 1 has no
  // standing wave to release, and the run says so (no rows, no period) beside one that runs.
  const Csv summary = run_fixed_free_bar(
      "sph-classical, fem", "  set Load = mode\n  set End time = 1\n",
      "subsection Method sph-classical\n  set Kind = sph-classical\n"
      "  set Number of particles = 21\nend\nsubsection Method fem\n  set Kind = fem\n"
      "  set Number of elements = 20\nend\n");
  ASSERT_EQ(summary.rows.size(), 2u);
  EXPECT_EQ(summary.rows[0].at("stable"), "0");
  EXPECT_EQ(summary.rows[0].at("steps"), "0");
  EXPECT_EQ(summary.rows[0].at("omega_h"), "nan");
  EXPECT_EQ(summary.rows[0].at("period_predicted"), "nan");
  EXPECT_EQ(summary.rows[1].at("stable"), "1");
  // Its block of the x-t field holds a line, so that the next run's panel stays its own.
  const std::string field =
      read_text(work / ("results-" + std::to_string(runs)) / "transient-field.csv");
  EXPECT_NE(field.find("nan,nan,nan,1,sph-classical,central-difference\n"), std::string::npos);
}

TEST_F(TransientRun, LumpedLinearElementsAtCourantOneAreExact)
{
  // dt = dx: the end displacement is the triangle wave to round-off (formulas section 10).
  // Linear B-splines with row-sum lumping are the same element, through the spline kind's own
  // end load and strain rows.
  const Csv summary = run_fixed_free_bar(
      "fem, spline-p1",
      "  set Time step unit = absolute\n  set Time step = 0.02\n  set Stations = 1; 0.5; 0.26\n",
      lumped_linear_methods(50));
  expect_exact_plane_wave(summary, 400, 50);
}

TEST_F(TransientRun, LumpedLinearElementsAtCourantOneStopTheImpactingBarExactly)
{
  // The bar strikes the wall at v0: behind the front from the wall it rests, compressed by
  // v0 / c (formulas section 10); at dt = dx every recorded u, v and stress is exact.
  const Csv summary = run_fixed_free_bar(
      "fem",
      "  set Load = impact\n  set Impact velocity = 0.02\n  set Time step unit = absolute\n"
      "  set Time step = 0.02\n  set End time = 2\n  set Stations = 1; 0.5; 0\n",
      "subsection Method fem\n  set Kind = fem\n  set Mass matrix = lumped\n"
      "  set Number of elements = 50\nend\n");
  EXPECT_EQ(summary.number(0, "steps"), 100);
  EXPECT_LT(summary.number(0, "u_error_max"), 1e-12);
  EXPECT_LT(summary.number(0, "v_error_max"), 1e-12);
  // The strain is a difference quotient over dx = L / 50: u's round-off, fifty times over.
  EXPECT_LT(summary.number(0, "stress_error_max"), 50 * 1e-13);
  // A sharp front: one cell, 0.8 spacings from 10% to 90% between two centres.
  EXPECT_NEAR(summary.number(0, "front_width"), 0.8, 1e-9);
}

TEST_F(TransientRun, ModeErrorFallsWithTheSquareOfTheTimeStep)
{
  // A discrete mode advanced by either scheme: the phase error per step is (w dt)^3 / 24
  // (central differences) and (w dt)^3 / 12 (average acceleration), so the error against
  // cos(w t) falls like dt^2 and the implicit scheme's is twice the explicit one's.
  const std::string methods =
      "subsection Method fem\n  set Kind = fem\n  set Number of elements = 20\nend\n"
      "subsection Method mfpm-corrected\n  set Kind = mfpm-corrected\n"
      "  set Number of particles = 21\nend\n";
  std::vector<Csv> summaries;
  for (const std::string dt : {"0.02", "0.01", "0.005"})
    summaries.push_back(run_fixed_free_bar(
        "fem, mfpm-corrected",
        "  set Load = mode\n  set Time step unit = absolute\n  set Time step = " + dt +
            "\n  set End time = 4\n  set Time integration = central-difference, "
            "average-acceleration\n",
        methods));
  for (std::size_t r = 0; r < summaries[0].rows.size(); ++r)
  {
    const std::string name =
        summaries[0].rows[r].at("method") + ", " + summaries[0].rows[r].at("scheme");
    for (std::size_t k = 0; k + 1 < summaries.size(); ++k)
      EXPECT_NEAR(std::log2(summaries[k].number(r, "u_error_l2") /
                            summaries[k + 1].number(r, "u_error_l2")),
                  2.0, 0.01)
          << name;
  }
  for (std::size_t r = 0; r < summaries[0].rows.size(); r += 2)
    EXPECT_NEAR(summaries[2].number(r + 1, "u_error_l2") / summaries[2].number(r, "u_error_l2"),
                2.0, 0.01)
        << summaries[2].rows[r].at("method");
}

TEST_F(TransientRun, SmoothInitialValueConvergesAtEachMethodsSpatialOrder)
{
  // The exact first mode of the fixed-free bar released from rest, u = sin(pi x / 2)
  // cos(pi t / 2), with a time step small enough that the spatial error dominates: linear
  // elements (both masses) and the corrected projection converge at 2, CSPM at 1 (its
  // boundary rows are first order).
  std::vector<Csv> summaries;
  for (const unsigned int n : {20u, 40u, 80u})
  {
    const std::string elements = std::to_string(n), particles = std::to_string(n + 1);
    summaries.push_back(run_fixed_free_bar(
        "fem, fem-lumped, mfpm-corrected, cspm",
        "  set Load = initial-value\n  set Initial displacement = sin(pi * x / 2)\n"
        "  set Exact displacement = sin(pi * x / 2) * cos(pi * t / 2)\n"
        "  set Time step unit = absolute\n  set Time step = 0.0005\n  set End time = 4\n"
        "  set Stations = 1; 0.5\n",
        "subsection Method fem\n  set Kind = fem\n  set Number of elements = " + elements +
            "\nend\nsubsection Method fem-lumped\n  set Kind = fem\n  set Mass matrix = "
            "lumped\n  set Number of elements = " +
            elements +
            "\nend\nsubsection Method mfpm-corrected\n  set Kind = mfpm-corrected\n"
            "  set Number of particles = " +
            particles +
            "\nend\nsubsection Method cspm\n  set Kind = cspm\n  set Number of particles = " +
            particles + "\nend\n"));
  }
  const std::map<std::string, double> order{
      {"fem", 2.0}, {"fem-lumped", 2.0}, {"mfpm-corrected", 2.0}, {"cspm", 1.0}};
  for (std::size_t r = 0; r < summaries[0].rows.size(); ++r)
  {
    const std::string method = summaries[0].rows[r].at("method");
    for (std::size_t k = 0; k + 1 < summaries.size(); ++k)
      EXPECT_NEAR(std::log2(summaries[k].number(r, "u_error_l2") /
                            summaries[k + 1].number(r, "u_error_l2")),
                  order.at(method), 0.08)
          << method << ", " << summaries[k].rows[r].at("N") << " unknowns";
  }
}

TEST_F(TransientRun, SmoothInitialValueConvergesAtPPlusOneForSplines)
{
  // The exact first mode of the fixed-free bar released from rest, as above, with the stations
  // reading the spline's field (not a coefficient) and the initial value interpolated at the
  // Greville points: at the element boundaries cubic splines converge at p + 1 = 4, the rate
  // of their interpolant, and quadratic ones at p + 2 = 4, the superconvergence of even degrees
  // at the knots. (Between the knots the quadratics' error mixes h^3 and h^4 terms.)
  std::vector<Csv> summaries;
  for (const unsigned int n : {4u, 8u, 16u})
  {
    const std::string elements = std::to_string(n);
    summaries.push_back(run_fixed_free_bar(
        "spline-p2, spline-p3",
        "  set Load = initial-value\n  set Initial displacement = sin(pi * x / 2)\n"
        "  set Exact displacement = sin(pi * x / 2) * cos(pi * t / 2)\n"
        "  set Time step unit = absolute\n  set Time step = 0.0001\n  set End time = 4\n"
        "  set Stations = 1; 0.5; 0.25\n  set Field rows = 0\n",
        "subsection Method spline-p2\n  set Kind = bspline\n  set Degree = 2\n"
        "  set Number of elements = " +
            elements +
            "\nend\nsubsection Method spline-p3\n  set Kind = bspline\n  set Degree = 3\n"
            "  set Number of elements = " +
            elements + "\nend\n"));
  }
  const std::map<std::string, double> order{{"spline-p2", 4.0}, {"spline-p3", 4.0}};
  for (std::size_t r = 0; r < summaries[0].rows.size(); ++r)
  {
    const std::string method = summaries[0].rows[r].at("method");
    for (std::size_t k = 0; k + 1 < summaries.size(); ++k)
      EXPECT_NEAR(std::log2(summaries[k].number(r, "u_error_l2") /
                            summaries[k + 1].number(r, "u_error_l2")),
                  order.at(method), 0.15)
          << method << ", " << summaries[k].rows[r].at("N") << " unknowns";
  }
}

TEST_F(TransientRun, LumpedBilinearElementsCarryThePlaneWaveExactlyOnTheSquare)
{
  // The square fixed at x = 0, free elsewhere, pulled at x = 1: d'Alembert's plane wave. For a
  // field constant in y, FE_Q(1) with lumped mass and Gauss stiffness is the bar's lumped
  // element in x, so dt = dx is exact at every station here too; so are the tensor-product
  // linear splines.
  const Csv summary =
      run_transient("set Dimension = 2\nset Methods = fem, spline-p1\nsubsection Domain\n"
                    "  set Boundary = left: fixed, right: free, bottom: free, top: free\nend\n"
                    "subsection Study transient\n  set Time step unit = absolute\n"
                    "  set Time step = 0.05\n  set Stations = 1 0.5; 0.5 0.5; 0.25 1\nend\n" +
                    lumped_linear_methods(20));
  expect_exact_plane_wave(summary, 160, 20);
}

TEST_F(TransientRun, LumpedTrilinearElementsCarryThePlaneWaveExactlyInTheCube)
{
  // The same plane wave in 3D: the unit cube fixed at x = 0, free elsewhere, dt = dx.
  const Csv summary = run_transient(
      "set Dimension = 3\nset Methods = fem, spline-p1\nsubsection Domain\n"
      "  set Boundary = left: fixed, right: free, bottom: free, top: free, front: free, "
      "back: free\nend\n"
      "subsection Study transient\n  set Time step unit = absolute\n"
      "  set Time step = 0.125\n  set Stations = 1 0.5 0.5; 0.5 0.25 0.75; 0 0.5 0.5\nend\n" +
      lumped_linear_methods(8));
  expect_exact_plane_wave(summary, 64, 8);
}

TEST_F(TransientRun, SmoothSplinesOnBoxesCarryTheBarsPlaneWave)
{
  // The box fixed at x = 0 and free elsewhere, pulled at x = L: the tensor-product splines'
  // solution is the bar's in x times the constant in the other directions (their partition of
  // unity), so every station records what the bar's splines do, to round-off, with their
  // ringing at the front. Cubic splines, consistent mass, the same time step.
  const std::string study = "subsection Study transient\n  set Time step unit = absolute\n"
                            "  set Time step = 0.01\n  set End time = 2\n"
                            "  set Rows per station = 50\n";
  const std::string method = "set Methods = spline\nsubsection Method spline\n"
                             "  set Kind = bspline\n  set Degree = 3\n"
                             "  set Number of elements = 12\nend\n";
  std::vector<Csv> histories;
  for (const std::string& dimension :
       {std::string("set Dimension = 1\nsubsection Bar\n  set Right end = free\nend\n" + study +
                    "  set Stations = 1; 0.5; 0\nend\n"),
        std::string("set Dimension = 2\nsubsection Domain\n  set Edge lengths = 1, 0.5\n"
                    "  set Boundary = left: fixed, right: free, bottom: free, top: free\nend\n" +
                    study + "  set Stations = 1 0.25; 0.5 0.1; 0 0.4\nend\n"),
        std::string("set Dimension = 3\nsubsection Domain\n  set Edge lengths = 1, 0.5, 0.5\n"
                    "  set Boundary = left: fixed, right: free, bottom: free, top: free, front: "
                    "free, back: free\nend\n" +
                    study + "  set Stations = 1 0.25 0.25; 0.5 0.1 0.4; 0 0.4 0.1\nend\n")})
  {
    const Csv summary = run_transient(dimension + method);
    ASSERT_EQ(summary.rows.size(), 1u);
    EXPECT_EQ(summary.rows[0].at("stable"), "1");
    histories.push_back(read_csv(work / ("results-" + std::to_string(runs)) / "transient.csv"));
  }
  const double g = 0.01;
  for (std::size_t d = 1; d < histories.size(); ++d)
  {
    ASSERT_EQ(histories[d].rows.size(), histories[0].rows.size()) << "dimension " << d + 1;
    for (std::size_t r = 0; r < histories[0].rows.size(); ++r)
    {
      const std::string where = "dimension " + std::to_string(d + 1) + ", row " + std::to_string(r);
      EXPECT_EQ(histories[d].rows[r].at("t"), histories[0].rows[r].at("t")) << where;
      EXPECT_NEAR(histories[d].number(r, "u"), histories[0].number(r, "u"), 1e-12 * g) << where;
      EXPECT_NEAR(histories[d].number(r, "v"), histories[0].number(r, "v"), 1e-10 * g) << where;
      EXPECT_NEAR(histories[d].number(r, "stress"), histories[0].number(r, "stress"), 1e-10 * g)
          << where;
    }
  }
  // Not a trivial history: the end moves out to about 2 g L at t = 2 (d'Alembert's peak).
  double largest = 0.0;
  for (std::size_t r = 0; r < histories[0].rows.size(); ++r)
    if (histories[0].rows[r].at("station") == "1")
      largest = std::max(largest, histories[0].number(r, "u"));
  EXPECT_NEAR(largest, 2.0 * g, 0.05 * g);
}

TEST_F(TransientRun, MembraneModeConvergesAtSecondOrderOnTheSquare)
{
  // u = sin(pi x) sin(pi y) cos(sqrt(2) pi t) on the fixed unit square, for bilinear elements
  // and the corrected projection.
  std::vector<Csv> summaries;
  for (const unsigned int n : {10u, 20u})
  {
    summaries.push_back(run_transient(
        "set Dimension = 2\nset Methods = fem, mfpm-corrected\n"
        "subsection Study transient\n  set Load = initial-value\n"
        "  set Initial displacement = sin(pi * x) * sin(pi * y)\n"
        "  set Exact displacement = sin(pi * x) * sin(pi * y) * cos(sqrt(2) * pi * t)\n"
        "  set Time step unit = absolute\n  set Time step = 0.001\n"
        "  set End time = 1.5\n  set Stations = 0.5 0.5; 0.3 0.7\nend\n"
        "subsection Method fem\n  set Kind = fem\n  set Number of elements = " +
        std::to_string(n) +
        "\nend\nsubsection Method mfpm-corrected\n  set Kind = mfpm-corrected\n"
        "  set Number of particles = " +
        std::to_string(n + 1) + "\nend\n"));
  }
  for (std::size_t r = 0; r < summaries[0].rows.size(); ++r)
    EXPECT_NEAR(
        std::log2(summaries[0].number(r, "u_error_l2") / summaries[1].number(r, "u_error_l2")), 2.0,
        0.15)
        << summaries[0].rows[r].at("method");
}

TEST_F(TransientRun, MembranePulseAsShippedWritesItsSnapshotsAndCarriesTheRing)
{
  const fs::path output = run_parameter_file("membrane-pulse");
  const Csv summary = read_csv(output / "transient-summary.csv");
  ASSERT_EQ(summary.rows.size(), 5u);
  const Csv history = read_csv(output / "transient.csv");
  for (std::size_t r = 0; r < summary.rows.size(); ++r)
  {
    const std::string run = summary.rows[r].at("run"), method = summary.rows[r].at("method");
    EXPECT_EQ(summary.rows[r].at("stable"), "1") << method;
    // A VTU per output time, with their series for ParaView, and the contact sheet.
    const std::string series = read_text(output / ("transient-" + run + ".pvd"));
    for (const std::string k : {"1", "2", "3", "4"})
    {
      EXPECT_TRUE(fs::exists(output / ("transient-" + run + "-" + k + ".vtu"))) << method;
      EXPECT_NE(series.find("transient-" + run + "-" + k + ".vtu"), std::string::npos) << method;
    }
    EXPECT_TRUE(fs::exists(output / ("transient-snapshots-" + run + ".png"))) << method;
    // The ring's crest passes station 2, 0.21 from the centre, near t = 0.2 (c = 1): before
    // t = 0.05 it is still at rest there.
    double before = 0.0, crest = 0.0;
    for (std::size_t h = 0; h < history.rows.size(); ++h)
      if (history.rows[h].at("run") == run && history.rows[h].at("station") == "2")
      {
        const double t = history.number(h, "t"), u = history.number(h, "u");
        if (t < 0.05)
          before = std::max(before, std::abs(u));
        else if (t < 0.3)
          crest = std::max(crest, u);
      }
    EXPECT_LT(before, 0.01) << method;
    EXPECT_GT(crest, 0.1) << method;
  }
}

TEST_F(TransientRun, CorrectedProjectionConvergesToTheFrontAtFirstOrder)
{
  std::vector<double> errors;
  for (const unsigned int n : {26u, 51u, 101u})
    errors.push_back(
        run_fixed_free_bar("mfpm-corrected", "",
                           "subsection Method mfpm-corrected\n  set Kind = mfpm-corrected\n"
                           "  set Number of particles = " +
                               std::to_string(n) + "\nend\n")
            .number(0, "u_error_l2"));
  // The front is a jump in the strain: the L2 error in time falls like dx (measured 0.92 and
  // 0.93 here, 0.97 from 101 to 201 particles).
  EXPECT_GT(std::log2(errors[0] / errors[1]), 0.8);
  EXPECT_GT(std::log2(errors[1] / errors[2]), 0.8);
}
} // namespace
} // namespace sphfem::testing

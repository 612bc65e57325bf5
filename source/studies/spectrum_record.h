#pragma once

#include <sphfem/core/result_file.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/studies/eigenvalue_counts.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// What a structural dynamicist reads off one spectrum.
struct SpectrumFigures
{
  double omega_max = 0.0; ///< c sqrt(max |lambda|)
  /// Complex, negative-real and near-zero-energy modes.
  EigenvalueCounts counts;
  unsigned int spurious = 0;
  /// Fractions of the computed modes with a known exact frequency.
  double within_1_percent = 0.0;
  double within_10_percent = 0.0;
  /// omega_h / omega above which a mode is an outlier frequency (NaN for a partial spectrum),
  /// and how many modes are above it.
  double outlier_threshold = std::numeric_limits<double>::quiet_NaN();
  unsigned int outliers = 0;

  /// Stability limit of the central-difference scheme, 2 / omega_max.
  double critical_time_step() const { return 2.0 / omega_max; }

  SpectrumFigures() = default;

  /// `highest` is the largest eigenvalue when the spectrum is partial (NaN otherwise);
  /// `lowest_wavenumber` the exact k_1 (NaN when unknown: no near-zero count).
  SpectrumFigures(const FrequencyRatioSpectrum& spectrum,
                  const double wave_speed,
                  const double highest,
                  const double lowest_wavenumber)
  {
    std::vector<std::complex<double>> eigenvalues;
    for (const SpectrumMode& mode : spectrum.modes)
      eigenvalues.push_back(mode.lambda);
    counts = count_eigenvalues(eigenvalues, lowest_wavenumber * lowest_wavenumber, highest);
    const double largest = counts.largest_magnitude;
    spurious = spectrum.n_spurious();
    omega_max = wave_speed * std::sqrt(std::isnan(highest) ? largest : highest);
    outlier_threshold = sphfem::outlier_threshold(spectrum);
    for (const SpectrumMode& mode : spectrum.modes)
      outliers += !mode.spurious && mode.omega_ratio > outlier_threshold;
    within_1_percent = spectrum.fraction_within(0.01);
    within_10_percent = spectrum.fraction_within(0.1);
  }
};

/// A mode of a reference discretisation found among a configuration's modes by its shape: the
/// computed mode of largest MAC with the reference's sampled at the configuration's unknowns.
struct ReferenceMatch
{
  /// The reference's mode number (from 1) and the computed mode's in sorted order.
  unsigned int reference_mode;
  unsigned int n;
  /// omega_h of the computed mode over the reference's omega of its mode.
  double omega_ratio;
  double mac;
};

/// One configuration's spectrum, as the study computed it.
struct SpectrumRecord
{
  std::string label;
  std::string description;
  FrequencyRatioSpectrum spectrum;
  SpectrumFigures figures;
  /// For a partial spectrum: how the highest eigenvalue was found.
  std::optional<HighestEigenvalue> highest;
  /// VTU files and the contact sheet of the first modes.
  std::vector<ResultFile> mode_shape_files;
  /// The label in `Methods` the configuration comes from, and the entries its sweep sets
  /// (empty if it is not swept: swept ones are drawn in the atlas).
  std::string base_label;
  std::vector<std::pair<std::string, std::string>> swept;
  /// With a reference configuration whose shapes are known: each reference mode's best match.
  std::vector<ReferenceMatch> reference_matches;

  /// Whether dt_crit comes from the upper bound of the eigenvalues: a stable step below the
  /// critical one.
  bool dt_crit_is_lower_bound() const { return highest && highest->is_upper_bound; }
};

/// The figures of `record`'s spectrum, with its highest eigenvalue where the spectrum is
/// partial.
inline SpectrumFigures
figures_of(const SpectrumRecord& record, const double wave_speed, const double lowest_wavenumber)
{
  const double highest =
      record.highest ? std::abs(record.highest->value) : std::numeric_limits<double>::quiet_NaN();
  return SpectrumFigures(record.spectrum, wave_speed, highest, lowest_wavenumber);
}

/// What the rank that computed a configuration sends the others: its record, or why it was
/// skipped, and the wall time of its stages (for run.json).
struct ConfigurationResult
{
  std::optional<SpectrumRecord> record;
  std::string skipped;
  std::map<std::string, double> times;
};

/// A result as bytes; the record's figures are not sent but recomputed from its spectrum.
std::string pack_configuration_result(const ConfigurationResult& result);

/// The result `pack_configuration_result` made, the record's figures computed as the study
/// computes them.
ConfigurationResult
unpack_configuration_result(const std::string& bytes, double wave_speed, double lowest_wavenumber);
} // namespace sphfem

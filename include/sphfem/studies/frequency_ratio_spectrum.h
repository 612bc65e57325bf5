#pragma once

#include <complex>
#include <vector>

namespace sphfem
{
struct Bar;

/// One computed mode against the exact mode of the same number.
struct SpectrumMode
{
  unsigned int n;              ///< 1, 2, ... in increasing Re(lambda)
  std::complex<double> lambda; ///< (omega_h / c)^2 as computed
  double omega_ratio;          ///< Re(sqrt(lambda)) / (omega_n / c)
};

/// omega_h / omega_n for every mode of a discretisation (seed section 4, Figure 3).
struct FrequencyRatioSpectrum
{
  std::vector<SpectrumMode> modes;
  /// A free-free bar's lowest eigenvalue is its rigid-body mode: reported here, not in modes.
  bool has_rigid_mode = false;
  std::complex<double> rigid_mode_lambda;

  unsigned int n_modes() const { return modes.size(); }
};

/// Pairs eigenvalues sorted by increasing real part with the exact modes of `bar`.
FrequencyRatioSpectrum
frequency_ratio_spectrum(const Bar& bar, const std::vector<std::complex<double>>& eigenvalues);
} // namespace sphfem

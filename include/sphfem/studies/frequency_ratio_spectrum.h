#pragma once

#include <complex>
#include <limits>
#include <vector>

namespace sphfem
{
struct Bar;
struct Eigenpairs;

/// One computed mode against the exact mode it is compared with.
struct SpectrumMode
{
  unsigned int n;              ///< the exact mode number it is compared with
  std::complex<double> lambda; ///< (omega_h / c)^2 as computed
  double omega_ratio;          ///< Re(sqrt(lambda)) / (omega_n / c)
  /// Modal assurance criterion against exact mode n (matched ordering only).
  double mac = std::numeric_limits<double>::quiet_NaN();
  /// Not identified with an exact mode of its own (matched ordering only).
  bool spurious = false;
};

/// omega_h / omega_n for every mode of a discretisation (seed section 4, Figure 3).
struct FrequencyRatioSpectrum
{
  std::vector<SpectrumMode> modes;
  /// How many modes the discretisation has (its unknowns, the rigid mode not counted); more
  /// than modes.size() for a partial spectrum.
  unsigned int total_modes = 0;
  /// Whether modes were matched to exact shapes (and `spurious` means anything).
  bool matched = false;
  /// A free-free bar's rigid-body mode: reported here, not in modes.
  bool has_rigid_mode = false;
  std::complex<double> rigid_mode_lambda;

  unsigned int n_modes() const { return modes.size(); }
};

/// The seed's reading: mode n is the n-th eigenvalue in increasing real part (after the
/// rigid mode of a free-free bar). `eigenvalues` are all of them, or the lowest ones of a
/// discretisation with `total_modes` modes (0: as many as eigenvalues, the rigid one aside).
FrequencyRatioSpectrum
frequency_ratio_spectrum(const Bar& bar,
                         const std::vector<std::complex<double>>& eigenvalues,
                         unsigned int total_modes = 0);

/// How computed modes are told from spurious ones in the matched ordering.
struct ModeMatching
{
  /// A mode whose largest MAC against every exact shape is below this resembles none.
  double minimum_mac = 0.5;
  /// A mode below this fraction of its exact frequency (also any mode with Re(lambda) < 0)
  /// has next to no strain energy: a spurious (near) zero-energy mode.
  double spurious_frequency_ratio = 0.1;
};

/// The exact shape of mode n of `bar` at x (n = 0: the rigid mode of a free-free bar):
/// sin(n pi x / L) fixed-fixed, cos(n pi x / L) free-free, sin((2n - 1) pi x / 2L) fixed-free,
/// cos((2n - 1) pi x / 2L) free-fixed.
double exact_mode_shape(const Bar& bar, unsigned int n, double x);

/// Each computed mode identified with an exact mode by its eigenvector: the exact mode of
/// largest modal assurance criterion MAC = |phi^H psi|^2 / (|phi|^2 |psi|^2), the shapes taken
/// at the unknowns' coordinates. When several modes pick the same exact mode, the one with
/// the largest MAC keeps it. The others, those resembling no exact mode and the zero-energy
/// ones are spurious: listed after the physical modes, in increasing Re(lambda), compared
/// with the exact mode they resemble most. For a partial spectrum (fewer eigenpairs than
/// `total_modes`, the discretisation's number of modes) the candidates are the exact modes
/// from half to twice the frequencies found, at most 4000 of them.
FrequencyRatioSpectrum matched_frequency_ratio_spectrum(const Bar& bar,
                                                        const std::vector<double>& coordinates,
                                                        const Eigenpairs& eigenpairs,
                                                        const ModeMatching& matching,
                                                        unsigned int total_modes = 0);
} // namespace sphfem

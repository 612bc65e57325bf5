#pragma once

#include <deal.II/base/point.h>

#include <complex>
#include <limits>
#include <string>
#include <vector>

namespace sphfem
{
template <int dim>
class ExactSpectrum;
struct Eigenpairs;

/// One computed mode against the exact mode it is compared with.
struct SpectrumMode
{
  unsigned int n;              ///< the exact mode number it is compared with (from 1)
  std::complex<double> lambda; ///< (omega_h / c)^2 as computed
  double omega_ratio;          ///< Re(sqrt(lambda)) / (omega_n / c); NaN if omega_n is unknown
  /// How much of the mode lies in the span of its exact cluster's shapes, |P phi|^2 / |phi|^2
  /// (for a single exact mode its modal assurance criterion); matched ordering only.
  double mac = std::numeric_limits<double>::quiet_NaN();
  /// Not identified with an exact mode of its own (matched ordering only).
  bool spurious = false;
  /// The branch of the exact mode it is compared with (P, S, S0, A1, ...); empty for the
  /// scalar wave.
  std::string branch = {};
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
  /// The eigenvalues of the body's rigid-body modes: reported here, not in modes.
  std::vector<std::complex<double>> rigid_mode_lambdas;
  /// The position in the eigenpairs of each mode (to find its eigenvector); in the sorted
  /// ordering mode k is eigenpair k plus the number of rigid modes.
  std::vector<unsigned int> eigenpair_of_mode;

  unsigned int n_modes() const { return modes.size(); }

  /// The fraction of the computed modes of known exact frequency within `tolerance` of it,
  /// spurious ones counting as not (NaN if no exact frequency is known).
  double fraction_within(double tolerance) const;
  /// The smallest exact mode number n whose computed frequency is off by more than
  /// `tolerance`, spurious modes aside; 0 if every computed one is within it.
  unsigned int first_mode_off(double tolerance) const;
  unsigned int n_spurious() const;
  bool has_rigid_modes() const { return !rigid_mode_lambdas.empty(); }
};

/// The seed's reading: mode n is the n-th eigenvalue in increasing real part (after the
/// rigid-body modes of a free body), compared with the n-th exact eigenvalue counted with its
/// multiplicity. `eigenvalues` are all of them, or the lowest ones of a discretisation with
/// `total_modes` modes (0: as many as eigenvalues, the rigid ones aside).
template <int dim>
FrequencyRatioSpectrum
frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                         const std::vector<std::complex<double>>& eigenvalues,
                         unsigned int total_modes = 0);

/// How computed modes are told from spurious ones in the matched ordering.
struct ModeMatching
{
  /// A mode whose largest MAC against every exact cluster is below this resembles none.
  double minimum_mac = 0.5;
  /// A mode below this fraction of its exact frequency (also any mode with Re(lambda) < 0)
  /// has next to no strain energy: a spurious (near) zero-energy mode.
  double spurious_frequency_ratio = 0.1;
};

/// Each computed mode identified with a cluster of exact modes of equal eigenvalue (a single
/// mode in 1D) by its eigenvector: the cluster of largest |P phi|^2 / |phi|^2, P the
/// orthogonal projection onto the span of the cluster's shapes taken at the unknowns
/// (coordinates[i], components[i]; components empty for a scalar field), over all components
/// at once (for a single shape psi the modal assurance criterion |phi^H psi|^2 / (|phi|^2
/// |psi|^2)). The rigid-body modes are the computed modes most in the span of the exact
/// rigid motions. A cluster of multiplicity m takes the m modes most like it; its modes are
/// numbered by increasing Re(lambda). The others, those resembling no cluster and the
/// zero-energy ones are spurious: listed after the physical modes, in increasing Re(lambda),
/// compared with the cluster they resemble most. For a partial spectrum (fewer eigenpairs than
/// `total_modes`, the discretisation's number of modes) the candidates are the clusters from
/// half to twice the frequencies found, at most 4000 modes. Needs exact.has_shapes().
/// In 2D and 3D the eigenvectors of every group of equal eigenvalues are first turned, within
/// their span, towards the exact shapes (a discrete eigenvalue may be shared by modes of
/// different exact eigenvalues): `eigenpairs` comes back with those vectors.
template <int dim>
FrequencyRatioSpectrum
matched_frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                                 const std::vector<dealii::Point<dim>>& coordinates,
                                 const std::vector<unsigned int>& components,
                                 Eigenpairs& eigenpairs,
                                 const ModeMatching& matching,
                                 unsigned int total_modes = 0);

/// The ratio omega_h / omega above which a mode is an outlier frequency (Cottrell, Reali,
/// Bazilevs and Hughes, CMAME 195 (2006)): its error omega_h / omega - 1 exceeds both 1% and
/// twice the largest |omega_h / omega - 1| of the bulk, the physical modes with n / N <= 0.9.
/// Only the top of a spectrum can have them. NaN for a partial spectrum (its top not
/// computed) or one without a bulk.
double outlier_threshold(const FrequencyRatioSpectrum& spectrum);
} // namespace sphfem

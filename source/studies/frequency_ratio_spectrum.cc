#include <sphfem/core/bar.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace sphfem
{
namespace
{
double omega_ratio(const Bar& bar, const std::complex<double> lambda, const unsigned int n)
{
  return std::sqrt(lambda).real() / bar.exact_wavenumber(n);
}
} // namespace

FrequencyRatioSpectrum
frequency_ratio_spectrum(const Bar& bar,
                         const std::vector<std::complex<double>>& eigenvalues,
                         const unsigned int total_modes)
{
  FrequencyRatioSpectrum spectrum;
  std::size_t first = 0;
  if (bar.has_rigid_mode() && !eigenvalues.empty())
  {
    spectrum.has_rigid_mode = true;
    spectrum.rigid_mode_lambda = eigenvalues[0];
    first = 1;
  }
  for (std::size_t i = first; i < eigenvalues.size(); ++i)
  {
    const unsigned int n = i - first + 1;
    spectrum.modes.push_back({n, eigenvalues[i], omega_ratio(bar, eigenvalues[i], n)});
  }
  spectrum.total_modes = total_modes > 0 ? total_modes : spectrum.modes.size();
  return spectrum;
}

double exact_mode_shape(const Bar& bar, const unsigned int n, const double x)
{
  const double k = n == 0 ? 0.0 : bar.exact_wavenumber(n);
  // Measured from the left end: a node if it is fixed, an antinode if it is free.
  return bar.left == EndCondition::fixed ? std::sin(k * x) : std::cos(k * x);
}

FrequencyRatioSpectrum matched_frequency_ratio_spectrum(const Bar& bar,
                                                        const std::vector<double>& coordinates,
                                                        const Eigenpairs& eigenpairs,
                                                        const ModeMatching& matching,
                                                        const unsigned int total_modes)
{
  const unsigned int n_points = coordinates.size();
  const unsigned int n_computed = eigenpairs.values.size();
  const unsigned int n_total =
      total_modes > 0 ? total_modes : (bar.has_rigid_mode() ? n_computed - 1 : n_computed);

  // Candidate exact modes first_exact .. n_modes: all of them, or for a partial spectrum
  // those from half to twice the wavenumbers found.
  unsigned int first_exact = bar.has_rigid_mode() ? 0 : 1;
  unsigned int n_modes = n_total;
  if (n_computed < n_total)
  {
    double k_low = std::numeric_limits<double>::max(), k_high = 0.0;
    for (const auto& lambda : eigenpairs.values)
    {
      const double k = std::sqrt(std::max(lambda.real(), 0.0));
      k_low = std::min(k_low, k);
      k_high = std::max(k_high, k);
    }
    const double k1 = bar.exact_wavenumber(1);
    // n grows like k / k1 for every end condition (k_n = (n - 1/2) k1 / (1/2) with one free end).
    const double per_mode = bar.exact_wavenumber(2) - k1;
    first_exact = bar.has_rigid_mode() && k_low < k1
                      ? 0
                      : std::max(1.0, std::floor((0.5 * k_low - k1) / per_mode));
    n_modes = std::min<double>(n_total, std::ceil((2.0 * k_high - k1) / per_mode) + 2 + n_computed);
    AssertThrow(
        n_modes + 1 - first_exact <= 4000,
        dealii::ExcMessage(
            "matched ordering of a partial spectrum compares with at most 4000 exact modes; "
            "these frequencies need " +
            std::to_string(n_modes + 1 - first_exact) + ": use the dense solver"));
  }

  // Unit columns: computed shapes phi_k and exact shapes psi_n (n = first_exact .. n_modes).
  Eigen::MatrixXcd phi(n_points, n_computed);
  for (unsigned int k = 0; k < n_computed; ++k)
    for (unsigned int i = 0; i < n_points; ++i)
      phi(i, k) = eigenpairs.vectors[k][i];
  phi.colwise().normalize();
  Eigen::MatrixXd psi(n_points, n_modes + 1 - first_exact);
  for (unsigned int n = first_exact; n <= n_modes; ++n)
    for (unsigned int i = 0; i < n_points; ++i)
      psi(i, n - first_exact) = exact_mode_shape(bar, n, coordinates[i]);
  psi.colwise().normalize();
  const Eigen::MatrixXd mac = (phi.adjoint() * psi.cast<std::complex<double>>()).cwiseAbs2();

  FrequencyRatioSpectrum spectrum;
  spectrum.matched = true;
  std::vector<unsigned int> best(n_computed);
  std::vector<double> best_mac(n_computed);
  for (unsigned int k = 0; k < n_computed; ++k)
  {
    Eigen::Index column;
    best_mac[k] = mac.row(k).maxCoeff(&column);
    best[k] = column + first_exact;
  }

  // The rigid mode is the computed mode most like a constant.
  int rigid = -1;
  if (bar.has_rigid_mode() && first_exact == 0)
  {
    Eigen::Index row;
    mac.col(0).maxCoeff(&row);
    rigid = row;
    spectrum.has_rigid_mode = true;
    spectrum.rigid_mode_lambda = eigenpairs.values[rigid];
  }

  // Claims on exact modes in decreasing MAC: the best match keeps the number.
  std::vector<unsigned int> order(n_computed);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](unsigned int a, unsigned int b) { return best_mac[a] > best_mac[b]; });
  std::vector<bool> taken(n_modes + 1, false);
  if (rigid >= 0)
    taken[0] = true;
  spectrum.total_modes = n_total;
  std::vector<SpectrumMode> physical, spurious;
  for (const unsigned int k : order)
  {
    if (static_cast<int>(k) == rigid)
      continue;
    unsigned int n = best[k];
    // A mode most like the constant (not the rigid one) is compared with the first mode.
    if (n == 0)
    {
      Eigen::Index column;
      mac.row(k).tail(mac.cols() - 1).maxCoeff(&column);
      n = column + 1;
    }
    const std::complex<double> lambda = eigenpairs.values[k];
    SpectrumMode mode{n, lambda, omega_ratio(bar, lambda, n), mac(k, n - first_exact), false};
    const bool zero_energy =
        lambda.real() < 0.0 || mode.omega_ratio < matching.spurious_frequency_ratio;
    if (best[k] == 0 || taken[n] || mode.mac < matching.minimum_mac || zero_energy)
    {
      mode.spurious = true;
      spurious.push_back(mode);
    }
    else
    {
      taken[n] = true;
      physical.push_back(mode);
    }
  }
  std::sort(physical.begin(), physical.end(),
            [](const auto& a, const auto& b) { return a.n < b.n; });
  std::sort(spurious.begin(), spurious.end(),
            [](const auto& a, const auto& b) { return a.lambda.real() < b.lambda.real(); });
  spectrum.modes = std::move(physical);
  spectrum.modes.insert(spectrum.modes.end(), spurious.begin(), spurious.end());
  return spectrum;
}
} // namespace sphfem

#include <sphfem/core/exact_spectrum.h>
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
double omega_ratio(const std::complex<double> lambda, const double wavenumber)
{
  return std::sqrt(lambda).real() / wavenumber;
}
} // namespace

template <int dim>
FrequencyRatioSpectrum
frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                         const std::vector<std::complex<double>>& eigenvalues,
                         const unsigned int total_modes)
{
  FrequencyRatioSpectrum spectrum;
  std::size_t first = 0;
  if (exact.has_rigid_mode() && !eigenvalues.empty())
  {
    spectrum.has_rigid_mode = true;
    spectrum.rigid_mode_lambda = eigenvalues[0];
    first = 1;
  }
  for (std::size_t i = first; i < eigenvalues.size(); ++i)
  {
    const unsigned int n = i - first + 1;
    spectrum.modes.push_back({n, eigenvalues[i], omega_ratio(eigenvalues[i], exact.wavenumber(n))});
    spectrum.eigenpair_of_mode.push_back(i);
  }
  spectrum.total_modes = total_modes > 0 ? total_modes : spectrum.modes.size();
  return spectrum;
}

template <int dim>
FrequencyRatioSpectrum
matched_frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                                 const std::vector<dealii::Point<dim>>& coordinates,
                                 const Eigenpairs& eigenpairs,
                                 const ModeMatching& matching,
                                 const unsigned int total_modes)
{
  AssertThrow(exact.has_shapes(),
              dealii::ExcMessage("matched ordering needs the exact mode shapes"));
  const unsigned int n_points = coordinates.size();
  const unsigned int n_computed = eigenpairs.values.size();
  const unsigned int n_total =
      total_modes > 0 ? total_modes : (exact.has_rigid_mode() ? n_computed - 1 : n_computed);

  // The candidate clusters: all of them, or for a partial spectrum those from half to twice
  // the wavenumbers found, with a margin of a few clusters on either side.
  std::vector<ExactCluster> clusters;
  bool with_rigid = exact.has_rigid_mode();
  if (n_computed < n_total)
  {
    double k_low = std::numeric_limits<double>::max(), k_high = 0.0;
    for (const auto& lambda : eigenpairs.values)
    {
      const double k = std::sqrt(std::max(lambda.real(), 0.0));
      k_low = std::min(k_low, k);
      k_high = std::max(k_high, k);
    }
    with_rigid = with_rigid && k_low < exact.wavenumber(1);
    const std::vector<ExactCluster> around = exact.between(0.5 * k_low, 2.0 * k_high);
    const unsigned int last_mode =
        (around.empty() ? exact.lowest(1).back().first_mode
                        : around.back().first_mode + around.back().multiplicity - 1) +
        n_computed + 2;
    const unsigned int first_mode =
        around.empty() ? 1 : std::max(1, int(around.front().first_mode) - 2);
    for (const ExactCluster& cluster : exact.lowest(std::min(last_mode, n_total)))
      if (cluster.first_mode + cluster.multiplicity > first_mode)
        clusters.push_back(cluster);
    const unsigned int n_candidates = clusters.empty() ? 0
                                                       : clusters.back().first_mode +
                                                             clusters.back().multiplicity -
                                                             clusters.front().first_mode;
    AssertThrow(
        n_candidates <= 4000,
        dealii::ExcMessage(
            "matched ordering of a partial spectrum compares with at most 4000 exact modes; "
            "these frequencies need " +
            std::to_string(n_candidates) + ": use the dense solver"));
  }
  else
    clusters = exact.lowest(n_total);

  // Unit columns: computed shapes phi_k, and the exact shapes of every cluster (the rigid
  // mode first), each cluster's made orthonormal (Gram-Schmidt; a single shape normalised).
  Eigen::MatrixXcd phi(n_points, n_computed);
  for (unsigned int k = 0; k < n_computed; ++k)
    for (unsigned int i = 0; i < n_points; ++i)
      phi(i, k) = eigenpairs.vectors[k][i];
  phi.colwise().normalize();
  std::vector<Eigen::MatrixXd> blocks;
  if (with_rigid)
    blocks.push_back(exact.rigid_mode_shape(coordinates));
  for (const ExactCluster& cluster : clusters)
    blocks.push_back(exact.shapes(cluster, coordinates));
  unsigned int n_columns = 0;
  std::vector<unsigned int> first_column;
  for (const auto& block : blocks)
  {
    first_column.push_back(n_columns);
    n_columns += block.cols();
  }
  Eigen::MatrixXd psi(n_points, n_columns);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (Eigen::Index j = 0; j < blocks[b].cols(); ++j)
    {
      Eigen::VectorXd column = blocks[b].col(j);
      for (Eigen::Index l = 0; l < j; ++l)
        column -= psi.col(first_column[b] + l).dot(column) * psi.col(first_column[b] + l);
      psi.col(first_column[b] + j) = column / column.norm();
    }
  const Eigen::MatrixXd mac_columns =
      (phi.adjoint() * psi.cast<std::complex<double>>()).cwiseAbs2();
  // score(k, b): the share of mode k in the span of block b.
  Eigen::MatrixXd score(n_computed, blocks.size());
  for (std::size_t b = 0; b < blocks.size(); ++b)
    score.col(b) = mac_columns.middleCols(first_column[b], blocks[b].cols()).rowwise().sum();
  const unsigned int first_cluster = with_rigid ? 1 : 0;

  FrequencyRatioSpectrum spectrum;
  spectrum.matched = true;
  spectrum.total_modes = n_total;
  std::vector<unsigned int> best(n_computed);
  std::vector<double> best_score(n_computed);
  for (unsigned int k = 0; k < n_computed; ++k)
  {
    Eigen::Index block;
    best_score[k] = score.row(k).maxCoeff(&block);
    best[k] = block;
  }

  // The rigid mode is the computed mode most like a constant.
  int rigid = -1;
  if (with_rigid)
  {
    Eigen::Index row;
    score.col(0).maxCoeff(&row);
    rigid = row;
    spectrum.has_rigid_mode = true;
    spectrum.rigid_mode_lambda = eigenpairs.values[rigid];
  }

  // Claims on clusters in decreasing score: the best matches keep the numbers.
  std::vector<unsigned int> order(n_computed);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](unsigned int a, unsigned int b) { return best_score[a] > best_score[b]; });
  std::vector<unsigned int> taken(blocks.size(), 0);
  struct Claim
  {
    SpectrumMode mode;
    unsigned int eigenpair;
    unsigned int block;
  };
  std::vector<Claim> physical, spurious;
  for (const unsigned int k : order)
  {
    if (static_cast<int>(k) == rigid)
      continue;
    unsigned int b = best[k];
    // A mode most like the constant (not the rigid one) is compared with the nearest cluster.
    if (b < first_cluster)
    {
      Eigen::Index column;
      score.row(k).tail(score.cols() - first_cluster).maxCoeff(&column);
      b = column + first_cluster;
    }
    const ExactCluster& cluster = clusters[b - first_cluster];
    const std::complex<double> lambda = eigenpairs.values[k];
    SpectrumMode mode{cluster.first_mode, lambda, omega_ratio(lambda, cluster.wavenumber),
                      score(k, b), false};
    const bool zero_energy =
        lambda.real() < 0.0 || mode.omega_ratio < matching.spurious_frequency_ratio;
    if (best[k] < first_cluster || taken[b] == cluster.multiplicity ||
        mode.mac < matching.minimum_mac || zero_energy)
    {
      mode.spurious = true;
      spurious.push_back({mode, k, b});
    }
    else
    {
      ++taken[b];
      physical.push_back({mode, k, b});
    }
  }
  // The modes of a cluster are numbered in increasing Re(lambda).
  std::sort(physical.begin(), physical.end(), [](const Claim& a, const Claim& b) {
    return a.block != b.block ? a.block < b.block : a.mode.lambda.real() < b.mode.lambda.real();
  });
  for (std::size_t i = 0; i < physical.size(); ++i)
    if (i > 0 && physical[i].block == physical[i - 1].block)
      physical[i].mode.n = physical[i - 1].mode.n + 1;
  std::sort(spurious.begin(), spurious.end(), [](const Claim& a, const Claim& b) {
    return a.mode.lambda.real() < b.mode.lambda.real();
  });
  for (const auto& list : {&physical, &spurious})
    for (const Claim& claim : *list)
    {
      spectrum.modes.push_back(claim.mode);
      spectrum.eigenpair_of_mode.push_back(claim.eigenpair);
    }
  return spectrum;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template FrequencyRatioSpectrum frequency_ratio_spectrum(                                        \
      const ExactSpectrum<dim>&, const std::vector<std::complex<double>>&, unsigned int);          \
  template FrequencyRatioSpectrum matched_frequency_ratio_spectrum(                                \
      const ExactSpectrum<dim>&, const std::vector<dealii::Point<dim>>&, const Eigenpairs&,        \
      const ModeMatching&, unsigned int);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

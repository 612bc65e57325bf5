#include <sphfem/core/exact_spectrum.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace sphfem
{
double FrequencyRatioSpectrum::fraction_within(const double tolerance) const
{
  unsigned int known = 0, within = 0;
  for (const SpectrumMode& mode : modes)
    if (!std::isnan(mode.omega_ratio))
    {
      ++known;
      within += !mode.spurious && std::abs(mode.omega_ratio - 1.0) <= tolerance;
    }
  return known == 0 ? std::numeric_limits<double>::quiet_NaN() : double(within) / known;
}

unsigned int FrequencyRatioSpectrum::first_mode_off(const double tolerance) const
{
  unsigned int first = 0;
  for (const SpectrumMode& mode : modes)
    if (!mode.spurious && !std::isnan(mode.omega_ratio) &&
        std::abs(mode.omega_ratio - 1.0) > tolerance && (first == 0 || mode.n < first))
      first = mode.n;
  return first;
}

unsigned int FrequencyRatioSpectrum::n_spurious() const
{
  unsigned int count = 0;
  for (const SpectrumMode& mode : modes)
    count += mode.spurious;
  return count;
}

namespace
{
double omega_ratio(const std::complex<double> lambda, const double wavenumber)
{
  return std::sqrt(lambda).real() / wavenumber;
}

/// The most exact modes a matching of a partial spectrum compares with, and of a whole one.
constexpr unsigned int maximum_candidates = 4000;
constexpr unsigned int maximum_dense_candidates = 20000;

/// Scores this close are a tie, which the lower cluster wins: the sampled shape of a mode
/// beyond what the unknowns resolve repeats that of a resolved one.
constexpr double score_tie = 1e-6;

/// Eigenvectors of one eigenvalue are any basis of its eigenspace, and in 2D and 3D a discrete
/// eigenvalue can be shared by modes of different exact eigenvalues (lumped Q1 on a square:
/// lambda_h(m) + lambda_h(n) is the same for many pairs (m, n)). Within every group of equal
/// computed eigenvalues the basis is turned, greedily, towards the exact shapes (the columns of
/// `psi`, orthonormal) that lie most in its span, so that each vector can be identified alone.
void align_degenerate_modes(const std::vector<std::complex<double>>& values,
                            const Eigen::MatrixXd& psi,
                            const std::vector<double>& column_wavenumbers,
                            Eigen::MatrixXcd& phi)
{
  double largest = 0.0;
  for (const auto& value : values)
    largest = std::max(largest, std::abs(value));
  for (std::size_t first = 0; first < values.size();)
  {
    std::size_t end = first + 1;
    while (end < values.size() && std::abs(values[end] - values[first]) <=
                                      1e-9 * std::max(std::abs(values[first]), 1e-6 * largest))
      ++end;
    const Eigen::Index size = end - first;
    if (size > 1)
    {
      // An orthonormal basis Q of the group's span, and Q^H psi.
      Eigen::MatrixXcd q = phi.middleCols(first, size);
      for (Eigen::Index j = 0; j < size; ++j)
      {
        for (Eigen::Index l = 0; l < j; ++l)
          q.col(j) -= q.col(l).dot(q.col(j)) * q.col(l);
        q.col(j).normalize();
      }
      // The exact shapes within a factor of four of the group's frequency, columns
      // [first_column, end_column) (they come in increasing wavenumber, the rigid mode first).
      const double k = std::sqrt(std::abs(values[first].real()));
      Eigen::Index first_column = 0, end_column = psi.cols();
      while (first_column < psi.cols() && column_wavenumbers[first_column] < 0.25 * k &&
             column_wavenumbers[first_column] > 0.0)
        ++first_column;
      while (end_column > first_column && column_wavenumbers[end_column - 1] > 4.0 * k)
        --end_column;
      const auto window = psi.middleCols(first_column, end_column - first_column);
      const Eigen::MatrixXd re = q.real().transpose() * window, im = q.imag().transpose() * window;
      const Eigen::MatrixXcd h = re.cast<std::complex<double>>() -
                                 std::complex<double>(0.0, 1.0) * im.cast<std::complex<double>>();
      // Coefficients in Q of the new basis vectors, chosen one by one.
      Eigen::MatrixXcd turn(size, 0);
      while (turn.cols() < size)
      {
        Eigen::Index best = -1;
        double best_norm = 1e-3;
        Eigen::VectorXcd best_vector;
        for (Eigen::Index column = 0; column < h.cols(); ++column)
        {
          Eigen::VectorXcd c = h.col(column);
          if (turn.cols() > 0)
            c -= turn * (turn.adjoint() * c);
          if (c.squaredNorm() > best_norm)
          {
            best = column;
            best_norm = c.squaredNorm();
            best_vector = c;
          }
        }
        if (best < 0)
          break;
        turn.conservativeResize(size, turn.cols() + 1);
        turn.col(turn.cols() - 1) = best_vector.normalized();
      }
      // What no exact shape accounts for keeps the rest of the span.
      for (Eigen::Index j = 0; turn.cols() < size && j < size; ++j)
      {
        Eigen::VectorXcd c = Eigen::VectorXcd::Unit(size, j);
        if (turn.cols() > 0)
          c -= turn * (turn.adjoint() * c);
        if (c.norm() > 1e-6)
        {
          turn.conservativeResize(size, turn.cols() + 1);
          turn.col(turn.cols() - 1) = c.normalized();
        }
      }
      phi.middleCols(first, size) = q * turn;
    }
    first = end;
  }
}
} // namespace

template <int dim>
FrequencyRatioSpectrum
frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                         const std::vector<std::complex<double>>& eigenvalues,
                         const unsigned int total_modes)
{
  FrequencyRatioSpectrum spectrum;
  const std::size_t first = std::min<std::size_t>(exact.n_rigid_modes(), eigenvalues.size());
  spectrum.rigid_mode_lambdas.assign(eigenvalues.begin(), eigenvalues.begin() + first);
  for (std::size_t i = first; i < eigenvalues.size(); ++i)
  {
    const unsigned int n = i - first + 1;
    SpectrumMode mode{n, eigenvalues[i], omega_ratio(eigenvalues[i], exact.wavenumber(n))};
    mode.branch = exact.branch(n);
    spectrum.modes.push_back(mode);
    spectrum.eigenpair_of_mode.push_back(i);
  }
  spectrum.total_modes = total_modes > 0 ? total_modes : spectrum.modes.size();
  return spectrum;
}

template <int dim>
FrequencyRatioSpectrum
matched_frequency_ratio_spectrum(const ExactSpectrum<dim>& exact,
                                 const std::vector<dealii::Point<dim>>& coordinates,
                                 const std::vector<unsigned int>& components,
                                 Eigenpairs& eigenpairs,
                                 const ModeMatching& matching,
                                 const unsigned int total_modes)
{
  AssertThrow(exact.has_shapes(),
              dealii::ExcMessage("matched ordering needs the exact mode shapes"));
  const unsigned int n_points = coordinates.size();
  const unsigned int n_computed = eigenpairs.values.size();
  const unsigned int n_rigid = exact.n_rigid_modes();
  const unsigned int n_total = total_modes > 0 ? total_modes : n_computed - n_rigid;
  // The unknowns are the components at the points: a grid has this many points.
  const unsigned int n_components =
      components.empty() ? 1 : *std::max_element(components.begin(), components.end()) + 1;

  // The candidate clusters: all of them, or for a partial spectrum those from half to twice
  // the wavenumbers found, with a margin of a few clusters on either side; `resolved` says
  // which modes of a candidate the unknowns resolve, where not all.
  std::vector<ExactCluster> clusters;
  std::map<std::size_t, std::vector<bool>> resolved;
  bool with_rigid = n_rigid > 0;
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
        n_candidates <= maximum_candidates,
        dealii::ExcMessage(
            "matched ordering of a partial spectrum compares with at most 4000 exact modes; "
            "these frequencies need " +
            std::to_string(n_candidates) + ": use the dense solver"));
  }
  else if (dim == 1)
    // On a line the n lowest exact modes are those n unknowns resolve.
    clusters = exact.lowest(n_total);
  else
  {
    // In 2D and 3D the modes the unknowns resolve are not the lowest ones by frequency (a 24 x
    // 24 grid resolves mode (23, 23) but not (1, 30)): the candidates reach to the Nyquist
    // wavenumber of the unknowns along a diagonal, sqrt(d) pi / (mean spacing), and the
    // sampled shapes of modes beyond the grid, aliases of resolved ones, lose their ties to
    // them (below).
    double volume = 1.0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      double low = std::numeric_limits<double>::max(), high = -low;
      for (const auto& point : coordinates)
      {
        low = std::min(low, point[d]);
        high = std::max(high, point[d]);
      }
      volume *= std::max(high - low, std::numeric_limits<double>::min());
    }
    const double nyquist = 1.1 * std::sqrt(double(dim)) * dealii::numbers::PI *
                           std::pow(n_points / n_components / volume, 1.0 / dim) *
                           exact.largest_speed_ratio();
    // On a box with its unknowns on grid lines, a mode of higher 1D mode number along a
    // direction than the unknowns have distinct coordinates there is an alias of a lower one,
    // not a candidate.
    std::array<unsigned int, dim> counts;
    for (unsigned int d = 0; d < dim; ++d)
    {
      std::vector<double> values;
      for (const auto& point : coordinates)
        values.push_back(point[d]);
      std::sort(values.begin(), values.end());
      const double extent = values.empty() ? 0.0 : values.back() - values.front();
      counts[d] = values.empty() ? 0 : 1;
      for (std::size_t i = 1; i < values.size(); ++i)
        counts[d] += values[i] - values[i - 1] > 1e-10 * extent;
    }
    const double lowest = exact.lowest(n_total).back().wavenumber;
    const double k_cut = std::isfinite(nyquist) ? std::max(nyquist, lowest) : lowest;
    for (const ExactCluster& cluster : exact.between(0.0, k_cut))
    {
      if (cluster.first_mode + cluster.multiplicity > maximum_dense_candidates + 1)
        break;
      const std::vector<bool> mask = exact.resolved_by(cluster, counts);
      if (std::find(mask.begin(), mask.end(), true) == mask.end())
        continue;
      clusters.push_back(cluster);
      resolved[clusters.size() - 1] = mask;
    }
  }

  const unsigned int first_cluster = with_rigid ? 1 : 0;
  // Unit columns: computed shapes phi_k, and the exact shapes of every cluster (the rigid
  // mode first), each cluster's made orthonormal (Gram-Schmidt; a single shape normalised).
  Eigen::MatrixXcd phi(n_points, n_computed);
  for (unsigned int k = 0; k < n_computed; ++k)
    for (unsigned int i = 0; i < n_points; ++i)
      phi(i, k) = eigenpairs.vectors[k][i];
  phi.colwise().normalize();
  std::vector<Eigen::MatrixXd> blocks;
  // The branch of every column of every block.
  std::vector<std::vector<std::string>> block_branches;
  if (with_rigid)
  {
    blocks.push_back(exact.rigid_mode_shapes(coordinates, components));
    block_branches.emplace_back(n_rigid, "rigid");
  }
  // How many computed modes each block can take: its modes the unknowns resolve.
  std::vector<unsigned int> capacity(with_rigid ? 1 : 0, n_rigid);
  for (std::size_t c = 0; c < clusters.size(); ++c)
  {
    const Eigen::MatrixXd shapes = exact.shapes(clusters[c], coordinates, components);
    const std::vector<std::string> branches = exact.branches(clusters[c]);
    const auto mask = resolved.find(c);
    if (mask == resolved.end())
    {
      blocks.push_back(shapes);
      block_branches.push_back(branches);
      capacity.push_back(clusters[c].multiplicity);
      continue;
    }
    Eigen::MatrixXd kept(shapes.rows(), std::count(mask->second.begin(), mask->second.end(), true));
    std::vector<std::string> kept_branches;
    for (Eigen::Index j = 0, column = 0; j < shapes.cols(); ++j)
      if (mask->second[j])
      {
        kept.col(column++) = shapes.col(j);
        kept_branches.push_back(branches[j]);
      }
    capacity.push_back(kept.cols());
    blocks.push_back(std::move(kept));
    block_branches.push_back(std::move(kept_branches));
  }
  unsigned int n_columns = 0;
  std::vector<unsigned int> first_column;
  for (const auto& block : blocks)
  {
    first_column.push_back(n_columns);
    n_columns += block.cols();
  }
  // A shape that the unknowns cannot tell from the cluster's others (sampled below their
  // resolution) adds nothing to the span and is dropped, rather than normalised noise.
  Eigen::MatrixXd psi = Eigen::MatrixXd::Zero(n_points, n_columns);
  for (std::size_t b = 0; b < blocks.size(); ++b)
    for (Eigen::Index j = 0; j < blocks[b].cols(); ++j)
    {
      Eigen::VectorXd column = blocks[b].col(j);
      const double norm = column.norm();
      for (Eigen::Index l = 0; l < j; ++l)
        column -= psi.col(first_column[b] + l).dot(column) * psi.col(first_column[b] + l);
      if (j == 0 || column.norm() > 1e-8 * norm)
        psi.col(first_column[b] + j) = column / column.norm();
    }
  if (dim > 1)
  {
    std::vector<double> column_wavenumbers;
    for (std::size_t b = 0; b < blocks.size(); ++b)
      column_wavenumbers.insert(column_wavenumbers.end(), blocks[b].cols(),
                                b < first_cluster ? 0.0 : clusters[b - first_cluster].wavenumber);
    align_degenerate_modes(eigenpairs.values, psi, column_wavenumbers, phi);
    for (unsigned int k = 0; k < n_computed; ++k)
      for (unsigned int i = 0; i < n_points; ++i)
        eigenpairs.vectors[k][i] = phi(i, k);
  }

  // score(k, b): the share of mode k in the span of block b, computed a batch of columns at a
  // time (in 1D all at once, the product the bar's numbers have always come from); with
  // branches, the column of block b most like mode k.
  Eigen::MatrixXd score(n_computed, blocks.size());
  const bool with_branches = exact.has_branches();
  Eigen::MatrixXi best_column =
      Eigen::MatrixXi::Zero(with_branches ? n_computed : 0, with_branches ? blocks.size() : 0);
  const Eigen::Index batch = dim == 1 ? std::max<Eigen::Index>(n_columns, 1) : 512;
  for (std::size_t b = 0; b < blocks.size();)
  {
    std::size_t end = b + 1;
    while (end < blocks.size() &&
           first_column[end] + blocks[end].cols() - first_column[b] <= unsigned(batch))
      ++end;
    const Eigen::Index width = first_column[end - 1] + blocks[end - 1].cols() - first_column[b];
    const Eigen::MatrixXd mac_columns =
        (phi.adjoint() * psi.middleCols(first_column[b], width).cast<std::complex<double>>())
            .cwiseAbs2();
    for (std::size_t c = b; c < end; ++c)
    {
      const auto block_columns =
          mac_columns.middleCols(first_column[c] - first_column[b], blocks[c].cols());
      score.col(c) = block_columns.rowwise().sum();
      if (with_branches)
        for (unsigned int k = 0; k < n_computed; ++k)
          block_columns.row(k).maxCoeff(&best_column(k, c));
    }
    b = end;
  }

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
    if (dim > 1)
      for (Eigen::Index b = 0; b < block; ++b)
        if (score(k, b) >= best_score[k] - score_tie)
        {
          best[k] = b;
          best_score[k] = score(k, b);
          break;
        }
  }

  // The rigid-body modes are the computed modes most like a rigid motion (for a scalar field
  // the constant).
  std::vector<bool> rigid(n_computed, false);
  if (with_rigid)
  {
    std::vector<unsigned int> by_score(n_computed);
    std::iota(by_score.begin(), by_score.end(), 0);
    std::stable_sort(by_score.begin(), by_score.end(),
                     [&](unsigned int a, unsigned int b) { return score(a, 0) > score(b, 0); });
    by_score.resize(std::min(n_rigid, n_computed));
    std::sort(by_score.begin(), by_score.end());
    for (const unsigned int k : by_score)
    {
      rigid[k] = true;
      spectrum.rigid_mode_lambdas.push_back(eigenpairs.values[k]);
    }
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
    if (rigid[k])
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
    if (with_branches)
      mode.branch = block_branches[b][best_column(k, b)];
    const bool zero_energy =
        lambda.real() < 0.0 || mode.omega_ratio < matching.spurious_frequency_ratio;
    if (best[k] < first_cluster || taken[b] == capacity[b] || mode.mac < matching.minimum_mac ||
        zero_energy)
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

double outlier_threshold(const FrequencyRatioSpectrum& spectrum)
{
  const double none = std::numeric_limits<double>::quiet_NaN();
  if (spectrum.n_modes() < spectrum.total_modes)
    return none;
  double bulk_error = none;
  for (const SpectrumMode& mode : spectrum.modes)
    if (!mode.spurious && std::isfinite(mode.omega_ratio) && mode.n <= 0.9 * spectrum.total_modes)
      bulk_error = std::isnan(bulk_error) ? std::abs(mode.omega_ratio - 1.0)
                                          : std::max(bulk_error, std::abs(mode.omega_ratio - 1.0));
  return std::isnan(bulk_error) ? none : 1.0 + std::max(0.01, 2.0 * bulk_error);
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template FrequencyRatioSpectrum frequency_ratio_spectrum(                                        \
      const ExactSpectrum<dim>&, const std::vector<std::complex<double>>&, unsigned int);          \
  template FrequencyRatioSpectrum matched_frequency_ratio_spectrum(                                \
      const ExactSpectrum<dim>&, const std::vector<dealii::Point<dim>>&,                           \
      const std::vector<unsigned int>&, Eigenpairs&, const ModeMatching&, unsigned int);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

#include <sphfem/core/exact_spectrum.h>

#include "mode_family.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace sphfem
{
namespace
{
/// Eigenvalues within this relative distance of a cluster's lowest one belong to that cluster.
constexpr double cluster_tolerance = 1e-12;

/// Each extension raises the wavenumber bound by this factor.
constexpr double bound_growth = 1.25;

/// Volume of the unit ball in dim dimensions, for Weyl's estimate of the wavenumber bound.
double unit_ball_volume(const int dim)
{
  const double pi = dealii::numbers::PI;
  return dim == 1 ? 2.0 : dim == 2 ? pi : 4.0 * pi / 3.0;
}

/// The wavenumber below which Weyl's law N(k) ~ g omega_d V k^d / (2 pi)^d puts n modes
/// (g modes per scalar mode), with a margin: where the enumeration starts. Too small only
/// costs further extensions.
double weyl_wavenumber(const int dim, const double volume, const double g, const unsigned int n)
{
  const double pi = dealii::numbers::PI;
  return 1.1 *
         std::pow(std::pow(2.0 * pi, dim) * n / (g * unit_ball_volume(dim) * volume), 1.0 / dim);
}
} // namespace

template <int dim>
struct ExactSpectrum<dim>::Implementation
{
  /// Null for a listed spectrum (the L-shape) or an unknown one.
  std::shared_ptr<const ModeFamily<dim>> family;
  /// The rigid-body modes of a spectrum without a family.
  unsigned int listed_rigid_modes = 0;
  bool branches = false;

  // The cache: every cluster with an eigenvalue up to complete_eigenvalue, whole, in order; the
  // mode groups of cluster c are groups[cluster_begin[c] .. cluster_begin[c + 1]). The const
  // queries extend it, so one spectrum must not be queried from several threads at once.
  mutable std::vector<ExactCluster> clusters;
  mutable std::vector<ModeGroup<dim>> groups;
  mutable std::vector<std::size_t> cluster_begin{0};
  mutable unsigned int n_listed_modes = 0;
  mutable double complete_eigenvalue = 0.0;
  mutable double bound_wavenumber = 0.0;

  bool is_infinite() const { return family != nullptr; }

  /// Recomputes the cache from every mode with k <= new_bound. The grouping runs from the lowest
  /// mode up, so the clusters already listed come out the same.
  void compute_below(const double new_bound) const
  {
    bound_wavenumber = new_bound;
    groups = family->modes_below(new_bound);
    std::sort(groups.begin(), groups.end());

    // A cluster is listed only if no mode above the bound could still join it.
    const double eigenvalue_bound = new_bound * new_bound;
    complete_eigenvalue = eigenvalue_bound * (1.0 - 4.0 * cluster_tolerance);
    clusters.clear();
    cluster_begin.assign(1, 0);
    n_listed_modes = 0;
    std::size_t next = 0;
    while (next < groups.size() && groups[next].eigenvalue <= complete_eigenvalue)
    {
      const double lowest = groups[next].eigenvalue;
      ExactCluster cluster{groups[next].wavenumber, 0, n_listed_modes + 1,
                           static_cast<unsigned int>(clusters.size())};
      while (next < groups.size() && groups[next].eigenvalue <= lowest * (1.0 + cluster_tolerance))
        cluster.multiplicity += groups[next++].multiplicity;
      n_listed_modes += cluster.multiplicity;
      clusters.push_back(cluster);
      cluster_begin.push_back(next);
    }
    groups.resize(next);
  }

  double next_bound(const double wanted) const
  {
    return std::max(bound_wavenumber * bound_growth, wanted);
  }

  double weyl(const unsigned int n) const
  {
    return weyl_wavenumber(dim, family->volume(), family->modes_per_scalar_mode(), n);
  }

  void ensure_modes(const unsigned int n) const
  {
    if (!is_infinite())
      return;
    while (n_listed_modes < n)
      compute_below(next_bound(weyl(n)));
  }

  void ensure_clusters(const std::size_t n) const
  {
    if (!is_infinite())
      return;
    while (clusters.size() < n)
      compute_below(next_bound(weyl(static_cast<unsigned int>(n))));
  }

  /// Lists every cluster with a wavenumber up to k.
  void ensure_complete(const double k) const
  {
    if (!is_infinite())
      return;
    AssertThrow(std::isfinite(k),
                dealii::ExcMessage("an infinite exact spectrum has no upper end: give a finite "
                                   "wavenumber"));
    while (k * k * (1.0 + cluster_tolerance) > complete_eigenvalue)
      compute_below(next_bound(k * (1.0 + 1e-9)));
  }

  void add_listed_cluster(const double wavenumber)
  {
    const unsigned int index = clusters.size();
    clusters.push_back({wavenumber, 1, index + 1, index});
    n_listed_modes = index + 1;
    cluster_begin.push_back(index + 1);
  }

  /// The cluster as listed here, after checking that it belongs to this spectrum.
  const ExactCluster& listed(const ExactCluster& cluster) const
  {
    ensure_clusters(cluster.index + 1);
    AssertThrow(cluster.index < clusters.size(),
                dealii::ExcMessage("the cluster does not belong to this exact spectrum"));
    const ExactCluster& known = clusters[cluster.index];
    AssertThrow(known.wavenumber == cluster.wavenumber &&
                    known.multiplicity == cluster.multiplicity,
                dealii::ExcMessage("the cluster does not belong to this exact spectrum"));
    return known;
  }
};

template <int dim>
ExactSpectrum<dim>::ExactSpectrum(std::unique_ptr<Implementation> implementation)
  : implementation(std::move(implementation))
{
}

template <int dim>
ExactSpectrum<dim>::ExactSpectrum(const ExactSpectrum& other)
  : implementation(std::make_unique<Implementation>(*other.implementation))
{
  if (implementation->family)
    implementation->family = implementation->family->clone();
}

template <int dim>
ExactSpectrum<dim>& ExactSpectrum<dim>::operator=(const ExactSpectrum& other)
{
  *implementation = *other.implementation;
  if (implementation->family)
    implementation->family = implementation->family->clone();
  return *this;
}

template <int dim>
ExactSpectrum<dim>::~ExactSpectrum() = default;

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::box(
    const std::array<double, dim>& lengths,
    const std::array<std::array<BoundaryCondition, 2>, dim>& lower_upper_conditions)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->family = make_box_modes<dim>(lengths, lower_upper_conditions);
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::elastic_box(const std::array<double, dim>& lengths,
                                                   const std::array<bool, dim>& periodic,
                                                   const double speed_ratio,
                                                   const std::array<double, dim>& normal_stress)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->family =
      make_elastic_box_modes<dim>(lengths, periodic, speed_ratio, normal_stress);
  implementation->branches = true;
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::lamb_strip(const double length,
                                                  const double thickness,
                                                  const double speed_ratio)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->family = make_lamb_modes<dim>(length, thickness, speed_ratio);
  implementation->branches = true;
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::ball(const double radius, const BoundaryCondition condition)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->family = make_radial_modes<dim>(radius, condition);
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::l_shape(const double size)
{
  AssertThrow(dim == 2, dealii::ExcMessage("the L-shaped membrane exists only in 2D"));
  AssertThrow(size > 0.0, dealii::ExcMessage("the L-shape needs a positive size"));
  // The eigenvalues for a = 1 (Fox, Henrici and Moler 1967; Betcke and Trefethen 2005).
  const double unit_eigenvalues[] = {9.6397238440219410527, 15.197251926454308, 19.739208802178716,
                                     29.521481114144848, 31.912635957137752};
  auto implementation = std::make_unique<Implementation>();
  for (const double eigenvalue : unit_eigenvalues)
    implementation->add_listed_cluster(std::sqrt(eigenvalue) / size);
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::reference(const std::vector<double>& wavenumbers,
                                                 const unsigned int n_rigid_modes)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->listed_rigid_modes = n_rigid_modes;
  for (const double wavenumber : wavenumbers)
    implementation->add_listed_cluster(wavenumber);
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::unknown(const unsigned int n_rigid_modes)
{
  auto implementation = std::make_unique<Implementation>();
  implementation->listed_rigid_modes = n_rigid_modes;
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
unsigned int ExactSpectrum<dim>::n_rigid_modes() const
{
  return implementation->family ? implementation->family->n_rigid_modes()
                                : implementation->listed_rigid_modes;
}

template <int dim>
bool ExactSpectrum<dim>::has_shapes() const
{
  return implementation->is_infinite();
}

template <int dim>
bool ExactSpectrum<dim>::has_branches() const
{
  return implementation->branches;
}

template <int dim>
double ExactSpectrum<dim>::largest_speed_ratio() const
{
  return implementation->family ? implementation->family->largest_speed_ratio() : 1.0;
}

template <int dim>
unsigned int ExactSpectrum<dim>::n_known_modes() const
{
  if (implementation->is_infinite())
    return std::numeric_limits<unsigned int>::max();
  return implementation->n_listed_modes;
}

template <int dim>
std::vector<ExactCluster> ExactSpectrum<dim>::lowest(const unsigned int n) const
{
  const unsigned int n_wanted = std::min(n, n_known_modes());
  implementation->ensure_modes(n_wanted);
  std::vector<ExactCluster> result;
  for (const ExactCluster& cluster : implementation->clusters)
  {
    if (cluster.first_mode > n_wanted)
      break;
    result.push_back(cluster);
  }
  return result;
}

template <int dim>
std::vector<ExactCluster> ExactSpectrum<dim>::between(const double k_low, const double k_high) const
{
  std::vector<ExactCluster> result;
  if (!(k_low <= k_high))
    return result;
  implementation->ensure_complete(k_high);
  for (const ExactCluster& cluster : implementation->clusters)
  {
    if (cluster.wavenumber > k_high)
      break;
    if (cluster.wavenumber >= k_low)
      result.push_back(cluster);
  }
  return result;
}

template <int dim>
double ExactSpectrum<dim>::wavenumber(const unsigned int n) const
{
  AssertThrow(n >= 1, dealii::ExcMessage("modes are counted from 1"));
  if (n > n_known_modes())
    return std::numeric_limits<double>::quiet_NaN();
  implementation->ensure_modes(n);
  const auto& clusters = implementation->clusters;
  const auto after = std::upper_bound(clusters.begin(), clusters.end(), n,
                                      [](const unsigned int mode, const ExactCluster& cluster) {
                                        return mode < cluster.first_mode;
                                      });
  return std::prev(after)->wavenumber;
}

template <int dim>
std::vector<bool> ExactSpectrum<dim>::resolved_by(const ExactCluster& cluster,
                                                  const std::array<unsigned int, dim>& counts) const
{
  const Implementation& spectrum = *implementation;
  spectrum.listed(cluster);
  std::vector<bool> resolved;
  for (std::size_t g = spectrum.cluster_begin[cluster.index];
       g < spectrum.cluster_begin[cluster.index + 1]; ++g)
  {
    const std::vector<bool> of_group = spectrum.family->resolved_by(spectrum.groups[g], counts);
    resolved.insert(resolved.end(), of_group.begin(), of_group.end());
  }
  return resolved;
}

template <int dim>
Eigen::MatrixXd ExactSpectrum<dim>::shapes(const ExactCluster& cluster,
                                           const std::vector<dealii::Point<dim>>& points,
                                           const std::vector<unsigned int>& components) const
{
  AssertThrow(has_shapes(), dealii::ExcMessage("this exact spectrum has no mode shapes"));
  AssertThrow(components.empty() || components.size() == points.size(),
              dealii::ExcMessage("one component per point, or none"));
  const Implementation& spectrum = *implementation;
  spectrum.listed(cluster);
  Eigen::MatrixXd values(points.size(), cluster.multiplicity);
  unsigned int column = 0;
  for (std::size_t g = spectrum.cluster_begin[cluster.index];
       g < spectrum.cluster_begin[cluster.index + 1]; ++g)
  {
    const ModeGroup<dim>& group = spectrum.groups[g];
    spectrum.family->shapes(group, points, components,
                            values.middleCols(column, group.multiplicity));
    column += group.multiplicity;
  }
  return values;
}

template <int dim>
std::vector<std::string> ExactSpectrum<dim>::branches(const ExactCluster& cluster) const
{
  const Implementation& spectrum = *implementation;
  if (!spectrum.is_infinite())
    return std::vector<std::string>(cluster.multiplicity);
  spectrum.listed(cluster);
  std::vector<std::string> labels;
  for (std::size_t g = spectrum.cluster_begin[cluster.index];
       g < spectrum.cluster_begin[cluster.index + 1]; ++g)
    labels.insert(labels.end(), spectrum.groups[g].multiplicity, spectrum.groups[g].branch);
  return labels;
}

template <int dim>
std::string ExactSpectrum<dim>::branch(const unsigned int n) const
{
  if (!has_branches() || n == 0 || n > n_known_modes())
    return "";
  implementation->ensure_modes(n);
  const auto& clusters = implementation->clusters;
  const auto after = std::upper_bound(clusters.begin(), clusters.end(), n,
                                      [](const unsigned int mode, const ExactCluster& cluster) {
                                        return mode < cluster.first_mode;
                                      });
  const ExactCluster& cluster = *std::prev(after);
  return branches(cluster)[n - cluster.first_mode];
}

template <int dim>
Eigen::MatrixXd
ExactSpectrum<dim>::rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                      const std::vector<unsigned int>& components) const
{
  if (!implementation->family)
    return Eigen::MatrixXd::Zero(points.size(), 0);
  return implementation->family->rigid_mode_shapes(points, components);
}

template class ExactSpectrum<1>;
template class ExactSpectrum<2>;
template class ExactSpectrum<3>;
} // namespace sphfem

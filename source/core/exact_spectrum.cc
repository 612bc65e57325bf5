#include <sphfem/core/exact_spectrum.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <boost/math/tools/toms748_solve.hpp>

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

/// The scan step for the zeros of J_m, J_m', j_l and j_l'. Consecutive zeros are at least about
/// pi apart (the local wavenumber of a Bessel function never exceeds 1; the closest pair, the
/// first two positive zeros of J_0, are 3.1 apart), so one sign change per step is certain.
constexpr double scan_step = 1.0;

/// What the spectrum describes; `listed` holds a fixed list of clusters (the L-shape) or none.
enum class Kind
{
  box,
  disc,
  ball,
  listed,
};

/// Volume of the unit ball in dim dimensions, for Weyl's estimate of the wavenumber bound.
double unit_ball_volume(const int dim)
{
  const double pi = dealii::numbers::PI;
  return dim == 1 ? 2.0 : dim == 2 ? pi : 4.0 * pi / 3.0;
}

/// The wavenumber below which Weyl's law N(k) ~ omega_d V k^d / (2 pi)^d puts n modes, with a
/// margin: where the enumeration starts. Too small only costs further extensions.
double weyl_wavenumber(const int dim, const double volume, const unsigned int n)
{
  const double pi = dealii::numbers::PI;
  return 1.1 * std::pow(std::pow(2.0 * pi, dim) * n / (unit_ball_volume(dim) * volume), 1.0 / dim);
}

/// The function whose positive zeros are x = k R for the disc or ball of radius R: J_m or J_m'
/// (disc), j_l or j_l' (ball).
double radial_characteristic(const Kind kind,
                             const BoundaryCondition condition,
                             const unsigned int order,
                             const double x)
{
  if (kind == Kind::disc)
  {
    if (condition == BoundaryCondition::fixed)
      return std::cyl_bessel_j(order, x);
    if (order == 0)
      return -std::cyl_bessel_j(1.0, x);
    return 0.5 * (std::cyl_bessel_j(order - 1.0, x) - std::cyl_bessel_j(order + 1.0, x));
  }
  if (condition == BoundaryCondition::fixed)
    return std::sph_bessel(order, x);
  if (order == 0)
    return -std::sph_bessel(1, x);
  return std::sph_bessel(order - 1, x) - (order + 1.0) / x * std::sph_bessel(order, x);
}

/// The zero of f in [a, b], where f(a) and f(b) have opposite signs, to full double precision
/// (Alefeld, Potra and Shi's TOMS 748 algorithm, from Boost.Math).
template <typename Function>
double bracketed_zero(const Function& f, double a, double b, double f_a, double f_b)
{
  std::uintmax_t iterations = 200;
  const auto bracket = boost::math::tools::toms748_solve(
      f, a, b, f_a, f_b, boost::math::tools::eps_tolerance<double>(), iterations);
  return 0.5 * (bracket.first + bracket.second);
}

/// The zeros of one order's radial function found so far, and how far it has been scanned.
struct OrderZeros
{
  std::vector<double> zeros;
  double scanned_to;
  double value_there;
};
} // namespace

template <int dim>
struct ExactSpectrum<dim>::Implementation
{
  /// One mode of a box, or the 1 (m = 0) or 2 (m >= 1) modes of a disc, or the 2l + 1 modes of
  /// a ball, of the same order and zero.
  struct ModeGroup
  {
    double eigenvalue;
    double wavenumber;
    unsigned int multiplicity;
    /// Box: the 1D mode index in each direction; disc or ball: the order m or l in indices[0].
    std::array<unsigned int, dim> indices;
    /// Box only: the 1D wavenumber k_i in each direction.
    std::array<double, dim> direction_wavenumbers;

    bool operator<(const ModeGroup& other) const
    {
      if (eigenvalue != other.eigenvalue)
        return eigenvalue < other.eigenvalue;
      return indices < other.indices;
    }
  };

  Kind kind = Kind::listed;
  std::array<double, dim> lengths{};
  std::array<std::array<BoundaryCondition, 2>, dim> conditions{};
  double radius = 1.0;
  BoundaryCondition condition = BoundaryCondition::fixed;
  bool rigid_mode = false;

  // The cache: every cluster with an eigenvalue up to complete_eigenvalue, whole, in order; the
  // mode groups of cluster c are groups[cluster_begin[c] .. cluster_begin[c + 1]). The const
  // queries extend it, so one spectrum must not be queried from several threads at once.
  mutable std::vector<ExactCluster> clusters;
  mutable std::vector<ModeGroup> groups;
  mutable std::vector<std::size_t> cluster_begin{0};
  mutable unsigned int n_listed_modes = 0;
  mutable double complete_eigenvalue = 0.0;
  mutable double bound_wavenumber = 0.0;
  mutable std::vector<OrderZeros> order_zeros;

  bool is_infinite() const { return kind != Kind::listed; }

  double volume() const
  {
    const double pi = dealii::numbers::PI;
    if (kind == Kind::disc)
      return pi * radius * radius;
    if (kind == Kind::ball)
      return 4.0 / 3.0 * pi * radius * radius * radius;
    double product = 1.0;
    for (const double length : lengths)
      product *= length;
    return product;
  }

  /// The 1D wavenumbers of formulas section 8, in exactly this floating-point form: the 1D
  /// regression baseline depends on it bit for bit.
  double direction_wavenumber(const unsigned int direction, const unsigned int index) const
  {
    const double pi = dealii::numbers::PI;
    const double length = lengths[direction];
    if (conditions[direction][0] == conditions[direction][1])
      return double(index) * pi / length;
    return (2.0 * index - 1.0) * pi / (2.0 * length);
  }

  /// Free-free directions start at the constant mode 0, all others at 1.
  unsigned int first_index(const unsigned int direction) const
  {
    return conditions[direction][0] == BoundaryCondition::free &&
                   conditions[direction][1] == BoundaryCondition::free
               ? 0
               : 1;
  }

  /// Appends every box mode of eigenvalue <= bound whose indices in directions below
  /// `direction` are those of `mode`, whose partial eigenvalue is `partial_sum`.
  void add_box_modes(const unsigned int direction,
                     const double partial_sum,
                     ModeGroup& mode,
                     const double bound,
                     std::vector<ModeGroup>& found) const
  {
    for (unsigned int index = first_index(direction);; ++index)
    {
      const double k = direction_wavenumber(direction, index);
      const double sum = partial_sum + k * k;
      if (sum > bound)
        return;
      mode.indices[direction] = index;
      mode.direction_wavenumbers[direction] = k;
      if (direction + 1 < dim)
        add_box_modes(direction + 1, sum, mode, bound, found);
      else if (sum > 0.0) // the all-zero index of an all-free box is the rigid-body mode
      {
        // With a single nonzero direction (always in 1D) k is that k_i itself, not sqrt(k_i^2).
        unsigned int n_nonzero = 0;
        double single_nonzero = 0.0;
        for (const double k_i : mode.direction_wavenumbers)
          if (k_i != 0.0)
          {
            ++n_nonzero;
            single_nonzero = k_i;
          }
        const double wavenumber = n_nonzero == 1 ? single_nonzero : std::sqrt(sum);
        mode.eigenvalue = sum;
        mode.wavenumber = wavenumber;
        found.push_back(mode);
      }
    }
  }

  /// Scans order `order` of the disc or ball for zeros up to x_bound.
  void scan_order(const unsigned int order, OrderZeros& state, const double x_bound) const
  {
    const auto f = [&](const double x) { return radial_characteristic(kind, condition, order, x); };
    while (state.scanned_to < x_bound)
    {
      const double a = state.scanned_to, b = a + scan_step;
      const double f_a = state.value_there, f_b = f(b);
      if (f_b == 0.0)
      {
        state.zeros.push_back(b);
        // The sign just after the zero; the next zero is more than a step away.
        state.value_there = -f_a;
      }
      else
      {
        if ((f_a < 0.0) != (f_b < 0.0))
          state.zeros.push_back(bracketed_zero(f, a, b, f_a, f_b));
        state.value_there = f_b;
      }
      state.scanned_to = b;
    }
  }

  /// Every disc or ball mode with x = k R <= x_bound, from the zeros of each order.
  std::vector<ModeGroup> radial_modes_below(const double x_bound) const
  {
    std::vector<ModeGroup> found;
    for (unsigned int order = 0;; ++order)
    {
      if (order == order_zeros.size())
      {
        // The first zero of J_m, J_m' (m >= 1), j_l and j_l' (l >= 1) lies above the order;
        // order 0 starts just above its zero of J_0' or j_0' at x = 0 (the rigid-body mode).
        const double start = order > 0 ? double(order) : 0.5;
        order_zeros.push_back({{}, start, radial_characteristic(kind, condition, order, start)});
      }
      OrderZeros& state = order_zeros[order];
      scan_order(order, state, x_bound);
      const bool has_zero_below = !state.zeros.empty() && state.zeros.front() <= x_bound;
      // The first zero increases with the order from order 1 on, so the first order without a
      // zero below the bound ends the search. Order 0 is exempt: the first zero of J_0' (3.83)
      // and of j_0' (4.49) lie above those of orders 1 and 2.
      if (!has_zero_below && order > 0)
        break;
      ModeGroup group{};
      group.indices[0] = order;
      group.multiplicity = kind == Kind::disc ? (order == 0 ? 1 : 2) : 2 * order + 1;
      for (const double zero : state.zeros)
      {
        if (zero > x_bound)
          break;
        group.wavenumber = zero / radius;
        group.eigenvalue = group.wavenumber * group.wavenumber;
        found.push_back(group);
      }
    }
    return found;
  }

  /// Recomputes the cache from every mode with k <= new_bound. The grouping runs from the lowest
  /// mode up, so the clusters already listed come out the same.
  void compute_below(const double new_bound) const
  {
    bound_wavenumber = new_bound;
    if (kind == Kind::box)
    {
      groups.clear();
      ModeGroup mode{};
      mode.multiplicity = 1;
      add_box_modes(0, 0.0, mode, new_bound * new_bound, groups);
    }
    else
      groups = radial_modes_below(new_bound * radius);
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

  void ensure_modes(const unsigned int n) const
  {
    if (!is_infinite())
      return;
    while (n_listed_modes < n)
      compute_below(next_bound(weyl_wavenumber(dim, volume(), n)));
  }

  void ensure_clusters(const std::size_t n) const
  {
    if (!is_infinite())
      return;
    while (clusters.size() < n)
      compute_below(next_bound(weyl_wavenumber(dim, volume(), static_cast<unsigned int>(n))));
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
}

template <int dim>
ExactSpectrum<dim>& ExactSpectrum<dim>::operator=(const ExactSpectrum& other)
{
  *implementation = *other.implementation;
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
  implementation->kind = Kind::box;
  implementation->lengths = lengths;
  implementation->conditions = lower_upper_conditions;
  implementation->rigid_mode = true;
  for (unsigned int d = 0; d < dim; ++d)
  {
    AssertThrow(lengths[d] > 0.0, dealii::ExcMessage("a box needs positive side lengths"));
    for (const BoundaryCondition condition : lower_upper_conditions[d])
      implementation->rigid_mode =
          implementation->rigid_mode && condition == BoundaryCondition::free;
  }
  return ExactSpectrum(std::move(implementation));
}

template <int dim>
ExactSpectrum<dim> ExactSpectrum<dim>::ball(const double radius, const BoundaryCondition condition)
{
  AssertThrow(dim == 2 || dim == 3,
              dealii::ExcMessage("the exact spectrum of a ball exists here for the disc (dim = 2) "
                                 "and the ball (dim = 3); in 1D use box()"));
  AssertThrow(radius > 0.0, dealii::ExcMessage("a disc or ball needs a positive radius"));
  auto implementation = std::make_unique<Implementation>();
  implementation->kind = dim == 2 ? Kind::disc : Kind::ball;
  implementation->radius = radius;
  implementation->condition = condition;
  implementation->rigid_mode = condition == BoundaryCondition::free;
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
ExactSpectrum<dim> ExactSpectrum<dim>::unknown()
{
  return ExactSpectrum(std::make_unique<Implementation>());
}

template <int dim>
bool ExactSpectrum<dim>::has_rigid_mode() const
{
  return implementation->rigid_mode;
}

template <int dim>
bool ExactSpectrum<dim>::has_shapes() const
{
  return implementation->is_infinite();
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
  spectrum.ensure_clusters(cluster.index + 1);
  std::vector<bool> resolved;
  for (std::size_t g = spectrum.cluster_begin[cluster.index];
       g < spectrum.cluster_begin[cluster.index + 1]; ++g)
  {
    bool within = true;
    if (spectrum.kind == Kind::box)
      for (unsigned int d = 0; d < dim; ++d)
        within = within && spectrum.groups[g].indices[d] - spectrum.first_index(d) + 1 <= counts[d];
    resolved.insert(resolved.end(), spectrum.groups[g].multiplicity, within);
  }
  return resolved;
}

template <int dim>
Eigen::MatrixXd ExactSpectrum<dim>::shapes(const ExactCluster& cluster,
                                           const std::vector<dealii::Point<dim>>& points) const
{
  AssertThrow(has_shapes(), dealii::ExcMessage("this exact spectrum has no mode shapes"));
  const Implementation& spectrum = *implementation;
  spectrum.ensure_clusters(cluster.index + 1);
  const ExactCluster& listed = spectrum.clusters[cluster.index];
  AssertThrow(listed.wavenumber == cluster.wavenumber &&
                  listed.multiplicity == cluster.multiplicity,
              dealii::ExcMessage("the cluster does not belong to this exact spectrum"));

  Eigen::MatrixXd values(points.size(), cluster.multiplicity);
  unsigned int column = 0;
  for (std::size_t g = spectrum.cluster_begin[cluster.index];
       g < spectrum.cluster_begin[cluster.index + 1]; ++g)
  {
    const auto& group = spectrum.groups[g];
    const unsigned int order = group.indices[0];
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const dealii::Point<dim>& p = points[i];
      if (spectrum.kind == Kind::box)
      {
        // sin(k_i x_i) from a fixed lower face, cos(k_i x_i) from a free one.
        double value = 1.0;
        for (unsigned int d = 0; d < dim; ++d)
        {
          const double k = group.direction_wavenumbers[d];
          const double factor = spectrum.conditions[d][0] == BoundaryCondition::fixed
                                    ? std::sin(k * p[d])
                                    : std::cos(k * p[d]);
          value = d == 0 ? factor : value * factor;
        }
        values(i, column) = value;
      }
      else if constexpr (dim == 2)
      {
        const double r = p.norm(), theta = std::atan2(p[1], p[0]);
        const double radial = std::cyl_bessel_j(order, group.wavenumber * r);
        values(i, column) = radial * (order == 0 ? 1.0 : std::cos(order * theta));
        if (order > 0)
          values(i, column + 1) = radial * std::sin(order * theta);
      }
      else if constexpr (dim == 3)
      {
        // Real spherical harmonics from std::sph_legendre, the normalised P_l^m, which stays
        // of order one where the plain P_l^m grows like (2l - 1)!!.
        const double r = p.norm();
        const double theta = r > 0.0 ? std::acos(std::clamp(p[2] / r, -1.0, 1.0)) : 0.0;
        const double phi = std::atan2(p[1], p[0]);
        const double radial = std::sph_bessel(order, group.wavenumber * r);
        values(i, column) = radial * std::sph_legendre(order, 0, theta);
        for (unsigned int m = 1; m <= order; ++m)
        {
          const double angular = radial * std::sph_legendre(order, m, theta);
          values(i, column + 2 * m - 1) = angular * std::cos(m * phi);
          values(i, column + 2 * m) = angular * std::sin(m * phi);
        }
      }
    }
    column += group.multiplicity;
  }
  return values;
}

template <int dim>
Eigen::MatrixXd
ExactSpectrum<dim>::rigid_mode_shape(const std::vector<dealii::Point<dim>>& points) const
{
  return Eigen::MatrixXd::Ones(points.size(), 1);
}

template class ExactSpectrum<1>;
template class ExactSpectrum<2>;
template class ExactSpectrum<3>;
} // namespace sphfem

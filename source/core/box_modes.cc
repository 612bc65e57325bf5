#include "mode_family.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <cstdlib>

namespace sphfem
{
namespace
{
/// A direction's index runs 0, 1, -1, 2, -2, ... in a periodic direction (cos and sin of
/// k x, with k = 2 pi m / L of either sign), otherwise from `first` upwards.
struct DirectionIndices
{
  bool periodic;
  int first;

  /// The k-th index of the direction, in order of increasing |k_i|.
  int at(const unsigned int k) const
  {
    if (!periodic)
      return first + int(k);
    return k % 2 == 1 ? int(k + 1) / 2 : -int(k) / 2;
  }
};

/// Appends every index vector of a box with sum_i k_i^2 <= bound, for directions below
/// `direction` those of `indices`; `wavenumber(d, index)` gives k_d. A periodic part's
/// vector is kept only once of its pair +-k: the first nonzero periodic index positive.
template <int dim, typename Wavenumber, typename Found>
void enumerate_box(const std::array<DirectionIndices, dim>& directions,
                   const Wavenumber& wavenumber,
                   const unsigned int direction,
                   const double partial_sum,
                   std::array<int, dim>& indices,
                   std::array<double, dim>& k,
                   const double bound,
                   bool periodic_sign_fixed,
                   Found&& found)
{
  for (unsigned int position = 0;; ++position)
  {
    // |k_d| never decreases along the indices: the first one beyond the bound ends the loop.
    const int index = directions[direction].at(position);
    const double k_d = wavenumber(direction, index);
    const double sum = partial_sum + k_d * k_d;
    if (sum > bound)
      return;
    if (directions[direction].periodic && !periodic_sign_fixed && index < 0)
      continue;
    indices[direction] = index;
    k[direction] = k_d;
    const bool fixed_now = periodic_sign_fixed || (directions[direction].periodic && index != 0);
    if (direction + 1 < dim)
      enumerate_box<dim>(directions, wavenumber, direction + 1, sum, indices, k, bound, fixed_now,
                         found);
    else
      found(indices, k, sum);
  }
}

/// Whether the 1D mode index of every direction is one the grid resolves: at most counts[d]
/// modes along a non-periodic direction (numbered from its first index), and in a periodic
/// direction |m| at most counts[d] / 2 (the cos of the Nyquist wave, `cosine`) or below it.
template <int dim>
bool within_grid(const std::array<DirectionIndices, dim>& directions,
                 const std::array<int, dim>& indices,
                 const std::array<unsigned int, dim>& counts,
                 const bool cosine)
{
  for (unsigned int d = 0; d < dim; ++d)
  {
    const int index = indices[d];
    if (directions[d].periodic)
    {
      const unsigned int twice = 2 * std::abs(index);
      if (twice > counts[d] || (!cosine && twice == counts[d]))
        return false;
    }
    else if (unsigned(index - directions[d].first + 1) > counts[d])
      return false;
  }
  return true;
}

/// What the scalar and the elastic box share: the edges, each direction's indices, which
/// modes a grid resolves, the volume.
template <int dim>
class BoxGeometry : public ModeFamily<dim>
{
public:
  explicit BoxGeometry(const std::array<double, dim>& lengths)
    : lengths(lengths)
  {
    for (unsigned int d = 0; d < dim; ++d)
      AssertThrow(lengths[d] > 0.0, dealii::ExcMessage("a box needs positive side lengths"));
  }

  std::vector<bool> resolved_by(const ModeGroup<dim>& group,
                                const std::array<unsigned int, dim>& counts) const override
  {
    std::vector<bool> resolved(group.multiplicity);
    for (unsigned int column = 0; column < group.multiplicity; ++column)
      resolved[column] = within_grid<dim>(directions, group.indices, counts, column == 0);
    return resolved;
  }

  double volume() const override
  {
    double product = 1.0;
    for (const double length : lengths)
      product *= length;
    return product;
  }

protected:
  std::array<double, dim> lengths;
  std::array<DirectionIndices, dim> directions;
};

/// The scalar wave -lap u = lambda u on [0, L_1] x ... x [0, L_d] (formulas section 8).
template <int dim>
class BoxModes : public BoxGeometry<dim>
{
public:
  std::shared_ptr<const ModeFamily<dim>> clone() const override
  {
    return std::make_shared<BoxModes>(*this);
  }

  BoxModes(const std::array<double, dim>& lengths,
           const std::array<std::array<BoundaryCondition, 2>, dim>& conditions)
    : BoxGeometry<dim>(lengths)
    , conditions(conditions)
  {
    for (unsigned int d = 0; d < dim; ++d)
    {
      const bool periodic = conditions[d][0] == BoundaryCondition::periodic;
      AssertThrow(periodic == (conditions[d][1] == BoundaryCondition::periodic),
                  dealii::ExcMessage("a periodic direction has both faces periodic"));
      for (const BoundaryCondition condition : conditions[d])
        AssertThrow(condition != BoundaryCondition::roller,
                    dealii::ExcMessage("the scalar wave has no roller faces"));
      const bool free_free = conditions[d][0] == BoundaryCondition::free &&
                             conditions[d][1] == BoundaryCondition::free;
      directions[d] = {periodic, periodic || free_free ? 0 : 1};
      rigid = rigid && (periodic || free_free);
    }
  }

  std::vector<ModeGroup<dim>> modes_below(const double bound) const override
  {
    std::vector<ModeGroup<dim>> found;
    std::array<int, dim> indices{};
    std::array<double, dim> k{};
    enumerate_box<dim>(
        directions, [&](const unsigned int d, const int index) { return wavenumber(d, index); }, 0,
        0.0, indices, k, bound * bound, false,
        [&](const std::array<int, dim>& mode, const std::array<double, dim>& k_mode,
            const double sum) {
          if (sum == 0.0) // the all-zero index of an all-free box is the rigid-body mode
            return;
          ModeGroup<dim> group;
          group.indices = mode;
          group.direction_wavenumbers = k_mode;
          group.eigenvalue = sum;
          // With a single nonzero direction (always in 1D) k is that k_i itself, not
          // sqrt(k_i^2): the 1D regression baseline depends on it bit for bit.
          unsigned int n_nonzero = 0;
          double single_nonzero = 0.0;
          for (const double k_i : k_mode)
            if (k_i != 0.0)
            {
              ++n_nonzero;
              single_nonzero = std::abs(k_i);
            }
          group.wavenumber = n_nonzero == 1 ? single_nonzero : std::sqrt(sum);
          group.multiplicity = has_periodic_wave(mode) ? 2 : 1;
          found.push_back(group);
        });
    return found;
  }

  void shapes(const ModeGroup<dim>& group,
              const std::vector<dealii::Point<dim>>& points,
              const std::vector<unsigned int>& /*components*/,
              Eigen::Ref<Eigen::MatrixXd> columns) const override
  {
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const dealii::Point<dim>& p = points[i];
      // sin(k_i x_i) from a fixed lower face, cos(k_i x_i) from a free one; cos and sin of
      // the phase k . x of the periodic directions.
      double value = 1.0, phase = 0.0;
      bool first = true;
      for (unsigned int d = 0; d < dim; ++d)
      {
        const double k = group.direction_wavenumbers[d];
        if (directions[d].periodic)
        {
          phase += k * p[d];
          continue;
        }
        const double factor =
            conditions[d][0] == BoundaryCondition::fixed ? std::sin(k * p[d]) : std::cos(k * p[d]);
        value = first ? factor : value * factor;
        first = false;
      }
      if (group.multiplicity == 2)
      {
        columns(i, 0) = value * std::cos(phase);
        columns(i, 1) = value * std::sin(phase);
      }
      else
        columns(i, 0) = value;
    }
  }

  unsigned int n_rigid_modes() const override { return rigid ? 1 : 0; }

  Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                    const std::vector<unsigned int>&) const override
  {
    return Eigen::MatrixXd::Ones(points.size(), rigid ? 1 : 0);
  }

private:
  /// The 1D wavenumbers of formulas section 8, in exactly this floating-point form: the 1D
  /// regression baseline depends on it bit for bit.
  double wavenumber(const unsigned int direction, const int index) const
  {
    const double pi = dealii::numbers::PI;
    const double length = lengths[direction];
    if (directions[direction].periodic)
      return 2.0 * index * pi / length;
    if (conditions[direction][0] == conditions[direction][1])
      return double(index) * pi / length;
    return (2.0 * index - 1.0) * pi / (2.0 * length);
  }

  bool has_periodic_wave(const std::array<int, dim>& indices) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      if (directions[d].periodic && indices[d] != 0)
        return true;
    return false;
  }

  using BoxGeometry<dim>::lengths;
  using BoxGeometry<dim>::directions;
  std::array<std::array<BoundaryCondition, 2>, dim> conditions;
  bool rigid = true;
};

/// Elasticity, rho omega^2 u = -div sigma, on a box each of whose directions is roller-roller
/// or periodic (formulas section 12), lambda = (omega / c_S)^2. Per wave vector k the
/// displacement is u_l = b_l g_l(x) with g_l the product over the roller directions j of
/// sin(k_j x_j) (j = l) or cos(k_j x_j), times cos / sin of the periodic phase (sin / -cos for
/// a periodic component); b || k is the P mode (lambda = (c_P / c_S)^2 |k|^2), every b
/// orthogonal to k in the span of the components that do not vanish an S mode (|k|^2).
/// A diagonal pre-stress sigma_0 adds (k . sigma_0 . k) / mu to both (the pre-stressed
/// continuum of formulas section 12), whose roller modes keep their shapes.
template <int dim>
class ElasticBoxModes : public BoxGeometry<dim>
{
public:
  std::shared_ptr<const ModeFamily<dim>> clone() const override
  {
    return std::make_shared<ElasticBoxModes>(*this);
  }

  ElasticBoxModes(const std::array<double, dim>& lengths,
                  const std::array<bool, dim>& periodic,
                  const double speed_ratio,
                  const std::array<double, dim>& normal_stress)
    : BoxGeometry<dim>(lengths)
    , periodic(periodic)
    , speed_ratio(speed_ratio)
    , normal_stress(normal_stress)
  {
    for (unsigned int d = 0; d < dim; ++d)
    {
      directions[d] = {periodic[d], 0};
      prestressed = prestressed || normal_stress[d] != 0.0;
      lowest_stress = std::min(lowest_stress, normal_stress[d]);
    }
    AssertThrow(speed_ratio > 1.0, dealii::ExcMessage("c_P exceeds c_S in a stable solid"));
    AssertThrow(lowest_stress > -1.0,
                dealii::ExcMessage("a compression beyond mu buckles the shear waves"));
  }

  std::vector<ModeGroup<dim>> modes_below(const double bound) const override
  {
    const double pi = dealii::numbers::PI;
    std::vector<ModeGroup<dim>> found;
    std::array<int, dim> indices{};
    std::array<double, dim> k{};
    const double ratio_squared = speed_ratio * speed_ratio;
    // A compression lowers lambda below |k|^2, to (1 + lowest_stress) |k|^2 at least.
    const double reach = bound * bound / (1.0 + lowest_stress);
    enumerate_box<dim>(
        directions,
        [&](const unsigned int d, const int index) {
          return (periodic[d] ? 2.0 : 1.0) * index * pi / lengths[d];
        },
        0, 0.0, indices, k, reach, false,
        [&](const std::array<int, dim>& mode, const std::array<double, dim>& k_mode,
            const double sum) {
          if (sum == 0.0) // translations along the periodic directions: rigid
            return;
          double shift = 0.0;
          for (unsigned int d = 0; d < dim; ++d)
            shift += normal_stress[d] * k_mode[d] * k_mode[d];
          dealii::Tensor<1, dim> wave;
          bool periodic_wave = false;
          for (unsigned int d = 0; d < dim; ++d)
          {
            wave[d] = k_mode[d];
            periodic_wave = periodic_wave || (periodic[d] && mode[d] != 0);
          }
          ModeGroup<dim> group;
          group.indices = mode;
          group.direction_wavenumbers = k_mode;
          group.multiplicity = periodic_wave ? 2 : 1;
          if (ratio_squared * sum + shift <= bound * bound)
          {
            group.eigenvalue = ratio_squared * sum + shift;
            group.wavenumber =
                prestressed ? std::sqrt(group.eigenvalue) : speed_ratio * std::sqrt(sum);
            group.amplitude = wave / wave.norm();
            group.branch = "P";
            found.push_back(group);
          }
          // The shear amplitudes: the components that can move (a roller component with
          // k_l = 0 vanishes identically), orthogonal to k.
          if (sum + shift > bound * bound)
            return;
          group.eigenvalue = sum + shift;
          group.wavenumber = std::sqrt(sum + shift);
          group.branch = "S";
          const dealii::Tensor<1, dim> along = wave / wave.norm();
          std::vector<dealii::Tensor<1, dim>> basis;
          for (unsigned int l = 0; l < dim; ++l)
          {
            if (!periodic[l] && k_mode[l] == 0.0)
              continue;
            dealii::Tensor<1, dim> b = dealii::Point<dim>::unit_vector(l);
            b -= (b * along) * along;
            for (const auto& previous : basis)
              b -= (b * previous) * previous;
            if (b.norm() > 1e-8)
              basis.push_back(b / b.norm());
          }
          for (std::size_t s = 0; s < basis.size(); ++s)
          {
            group.amplitude = basis[s];
            group.variant = s;
            found.push_back(group);
          }
        });
    return found;
  }

  void shapes(const ModeGroup<dim>& group,
              const std::vector<dealii::Point<dim>>& points,
              const std::vector<unsigned int>& components,
              Eigen::Ref<Eigen::MatrixXd> columns) const override
  {
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const dealii::Point<dim>& p = points[i];
      const unsigned int l = components.empty() ? 0 : components[i];
      double g = group.amplitude[l], phase = 0.0;
      for (unsigned int j = 0; j < dim; ++j)
      {
        const double k = group.direction_wavenumbers[j];
        if (periodic[j])
          phase += k * p[j];
        else
          g *= j == l ? std::sin(k * p[j]) : std::cos(k * p[j]);
      }
      if (group.multiplicity == 1)
        columns(i, 0) = g;
      else if (!periodic[l])
      {
        columns(i, 0) = g * std::cos(phase);
        columns(i, 1) = g * std::sin(phase);
      }
      else
      {
        columns(i, 0) = g * std::sin(phase);
        columns(i, 1) = -g * std::cos(phase);
      }
    }
  }

  double modes_per_scalar_mode() const override { return dim; }
  double largest_speed_ratio() const override { return speed_ratio; }

  unsigned int n_rigid_modes() const override
  {
    unsigned int n = 0;
    for (const bool p : periodic)
      n += p;
    return n;
  }

  Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                    const std::vector<unsigned int>& components) const override
  {
    Eigen::MatrixXd shapes = Eigen::MatrixXd::Zero(points.size(), n_rigid_modes());
    for (unsigned int d = 0, column = 0; d < dim; ++d)
      if (periodic[d])
      {
        for (std::size_t i = 0; i < points.size(); ++i)
          shapes(i, column) = (components.empty() ? 0u : components[i]) == d ? 1.0 : 0.0;
        ++column;
      }
    return shapes;
  }

private:
  using BoxGeometry<dim>::lengths;
  using BoxGeometry<dim>::directions;
  std::array<bool, dim> periodic;
  double speed_ratio;
  std::array<double, dim> normal_stress;
  bool prestressed = false;
  double lowest_stress = 0.0;
};
} // namespace

template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_box_modes(const std::array<double, dim>& lengths,
               const std::array<std::array<BoundaryCondition, 2>, dim>& conditions)
{
  return std::make_unique<BoxModes<dim>>(lengths, conditions);
}

template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_elastic_box_modes(const std::array<double, dim>& lengths,
                       const std::array<bool, dim>& periodic,
                       const double speed_ratio,
                       const std::array<double, dim>& normal_stress)
{
  return std::make_unique<ElasticBoxModes<dim>>(lengths, periodic, speed_ratio, normal_stress);
}

template std::unique_ptr<ModeFamily<1>>
make_box_modes<1>(const std::array<double, 1>&,
                  const std::array<std::array<BoundaryCondition, 2>, 1>&);
template std::unique_ptr<ModeFamily<2>>
make_box_modes<2>(const std::array<double, 2>&,
                  const std::array<std::array<BoundaryCondition, 2>, 2>&);
template std::unique_ptr<ModeFamily<3>>
make_box_modes<3>(const std::array<double, 3>&,
                  const std::array<std::array<BoundaryCondition, 2>, 3>&);
template std::unique_ptr<ModeFamily<1>> make_elastic_box_modes<1>(const std::array<double, 1>&,
                                                                  const std::array<bool, 1>&,
                                                                  double,
                                                                  const std::array<double, 1>&);
template std::unique_ptr<ModeFamily<2>> make_elastic_box_modes<2>(const std::array<double, 2>&,
                                                                  const std::array<bool, 2>&,
                                                                  double,
                                                                  const std::array<double, 2>&);
template std::unique_ptr<ModeFamily<3>> make_elastic_box_modes<3>(const std::array<double, 3>&,
                                                                  const std::array<bool, 3>&,
                                                                  double,
                                                                  const std::array<double, 3>&);
} // namespace sphfem

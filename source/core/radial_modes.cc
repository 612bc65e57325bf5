#include "mode_family.h"
#include "scanned_zeros.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
namespace
{
/// The scan step for the zeros of J_m, J_m', j_l and j_l'. Consecutive zeros are at least about
/// pi apart (the local wavenumber of a Bessel function never exceeds 1; the closest pair, the
/// first two positive zeros of J_0, are 3.1 apart), so one sign change per step is certain.
constexpr double scan_step = 1.0;

/// The scalar wave on the disc (dim = 2) or ball (dim = 3) of radius R about the origin, its
/// whole boundary fixed or free (formulas section 8). Disc: k = j_{m,s} / R, the zeros of J_m
/// (fixed) or J_m' (free), shapes J_m(k r) cos(m theta) and J_m(k r) sin(m theta). Ball:
/// k = z_{l,s} / R, the zeros of j_l or j_l', shapes j_l(k r) times the 2l + 1 real spherical
/// harmonics of degree l. The zero of J_0' (j_0') at 0 is the rigid-body mode of a free body.
template <int dim>
class RadialModes : public ModeFamily<dim>
{
public:
  std::shared_ptr<const ModeFamily<dim>> clone() const override
  {
    return std::make_shared<RadialModes>(*this);
  }

  RadialModes(const double radius, const BoundaryCondition condition)
    : radius(radius)
    , condition(condition)
  {
    AssertThrow(dim == 2 || dim == 3,
                dealii::ExcMessage("the exact spectrum of a ball exists here for the disc (dim "
                                   "= 2) and the ball (dim = 3); in 1D use a box"));
    AssertThrow(radius > 0.0, dealii::ExcMessage("a disc or ball needs a positive radius"));
    AssertThrow(condition == BoundaryCondition::fixed || condition == BoundaryCondition::free,
                dealii::ExcMessage("the disc and the ball are fixed or free"));
  }

  std::vector<ModeGroup<dim>> modes_below(const double bound) const override
  {
    const double x_bound = bound * radius;
    std::vector<ModeGroup<dim>> found;
    for (unsigned int order = 0;; ++order)
    {
      if (order == order_zeros.size())
      {
        // The first zero of J_m, J_m' (m >= 1), j_l and j_l' (l >= 1) lies above the order;
        // order 0 starts just above its zero of J_0' or j_0' at x = 0 (the rigid-body mode).
        const double start = order > 0 ? double(order) : 0.5;
        order_zeros.emplace_back(start, characteristic(order, start));
      }
      ScannedZeros& state = order_zeros[order];
      state.scan([&](const double x) { return characteristic(order, x); }, x_bound, scan_step);
      const bool has_zero_below = !state.zeros.empty() && state.zeros.front() <= x_bound;
      // The first zero increases with the order from order 1 on, so the first order without a
      // zero below the bound ends the search. Order 0 is exempt: the first zero of J_0' (3.83)
      // and of j_0' (4.49) lie above those of orders 1 and 2.
      if (!has_zero_below && order > 0)
        break;
      ModeGroup<dim> group;
      group.indices[0] = order;
      group.multiplicity = dim == 2 ? (order == 0 ? 1 : 2) : 2 * order + 1;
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

  void shapes(const ModeGroup<dim>& group,
              const std::vector<dealii::Point<dim>>& points,
              const std::vector<unsigned int>& /*components*/,
              Eigen::Ref<Eigen::MatrixXd> columns) const override
  {
    const unsigned int order = group.indices[0];
    for (std::size_t i = 0; i < points.size(); ++i)
    {
      const dealii::Point<dim>& p = points[i];
      if constexpr (dim == 2)
      {
        const double r = p.norm(), theta = std::atan2(p[1], p[0]);
        const double radial = std::cyl_bessel_j(order, group.wavenumber * r);
        columns(i, 0) = radial * (order == 0 ? 1.0 : std::cos(order * theta));
        if (order > 0)
          columns(i, 1) = radial * std::sin(order * theta);
      }
      else if constexpr (dim == 3)
      {
        // Real spherical harmonics from std::sph_legendre, the normalised P_l^m, which stays
        // of order one where the plain P_l^m grows like (2l - 1)!!.
        const double r = p.norm();
        const double theta = r > 0.0 ? std::acos(std::clamp(p[2] / r, -1.0, 1.0)) : 0.0;
        const double phi = std::atan2(p[1], p[0]);
        const double radial = std::sph_bessel(order, group.wavenumber * r);
        columns(i, 0) = radial * std::sph_legendre(order, 0, theta);
        for (unsigned int m = 1; m <= order; ++m)
        {
          const double angular = radial * std::sph_legendre(order, m, theta);
          columns(i, 2 * m - 1) = angular * std::cos(m * phi);
          columns(i, 2 * m) = angular * std::sin(m * phi);
        }
      }
    }
  }

  double volume() const override
  {
    const double pi = dealii::numbers::PI;
    return dim == 2 ? pi * radius * radius : 4.0 / 3.0 * pi * radius * radius * radius;
  }

  unsigned int n_rigid_modes() const override
  {
    return condition == BoundaryCondition::free ? 1 : 0;
  }

  Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                    const std::vector<unsigned int>&) const override
  {
    return Eigen::MatrixXd::Ones(points.size(), n_rigid_modes());
  }

private:
  /// The function whose positive zeros are x = k R: J_m or J_m' (disc), j_l or j_l' (ball).
  double characteristic(const unsigned int order, const double x) const
  {
    if (dim == 2)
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

  double radius;
  BoundaryCondition condition;
  mutable std::vector<ScannedZeros> order_zeros;
};
} // namespace

template <int dim>
std::unique_ptr<ModeFamily<dim>> make_radial_modes(const double radius,
                                                   const BoundaryCondition condition)
{
  return std::make_unique<RadialModes<dim>>(radius, condition);
}

template std::unique_ptr<ModeFamily<1>> make_radial_modes<1>(double, BoundaryCondition);
template std::unique_ptr<ModeFamily<2>> make_radial_modes<2>(double, BoundaryCondition);
template std::unique_ptr<ModeFamily<3>> make_radial_modes<3>(double, BoundaryCondition);
} // namespace sphfem

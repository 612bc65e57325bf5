#include "mode_family.h"
#include "scanned_zeros.h"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <cmath>
#include <complex>
#include <map>

namespace sphfem
{
namespace
{
/// cos(s y) and sin(s y) / s as functions of z = s^2, either sign (cosh and sinh for z < 0):
/// entire in z, so that the Rayleigh-Lamb functions below are real and free of branch cuts.
double cosine_of(const double z, const double y)
{
  return z >= 0.0 ? std::cos(std::sqrt(z) * y) : std::cosh(std::sqrt(-z) * y);
}

double sine_over(const double z, const double y)
{
  if (z > 0.0)
    return std::sin(std::sqrt(z) * y) / std::sqrt(z);
  if (z < 0.0)
    return std::sinh(std::sqrt(-z) * y) / std::sqrt(-z);
  return y;
}

/// The symmetric (u_x even about the mid-plane) and antisymmetric families.
enum Family : int
{
  symmetric = 0,
  antisymmetric = 1
};

/// Each family's steps per scan interval: the scan resolves roots further apart than this
/// fraction of min(k, pi / H).
constexpr double steps_per_interval = 400.0;

/// The elastic strip [0, L] x [0, H], periodic in x, its faces y = 0 and y = H free, in
/// plane strain or plane stress (which enter only through c_P / c_S), lambda = (omega / c_S)^2
/// (formulas section 12). With b = H / 2, kappa = omega / c_S, p^2 = kappa^2 / r^2 - k^2,
/// q^2 = kappa^2 - k^2 (r = c_P / c_S) and the displacement potentials f(y) e^(ikx),
/// g(y) e^(ikx) about the mid-plane, the stress-free faces give the Rayleigh-Lamb equations
///   symmetric:     (q^2 - k^2)^2 cos(pb) sin(qb) / q + 4 k^2 p^2 sin(pb) / p cos(qb) = 0,
///   antisymmetric: 4 k^2 q^2 cos(pb) sin(qb) / q + (q^2 - k^2)^2 sin(pb) / p cos(qb) = 0,
/// the forms of the tan(qb) / tan(pb) relations multiplied out, entire in p^2 and q^2.
/// Their roots at k = 2 pi m / L, m >= 1, are found by scanning kappa for sign changes and
/// TOMS 748, each a pair of modes (cos and sin along x); at k = 0 the thickness-shear modes
/// kappa = n pi / H and thickness-stretch modes kappa = r n pi / H, and the two translations.
template <int dim>
class LambModes : public ModeFamily<dim>
{
public:
  std::shared_ptr<const ModeFamily<dim>> clone() const override
  {
    return std::make_shared<LambModes>(*this);
  }

  LambModes(const double length, const double thickness, const double speed_ratio)
    : length(length)
    , thickness(thickness)
    , speed_ratio(speed_ratio)
  {
    AssertThrow(dim == 2, dealii::ExcMessage("the Rayleigh-Lamb strip is two-dimensional"));
    AssertThrow(length > 0.0 && thickness > 0.0,
                dealii::ExcMessage("the strip needs a positive length and thickness"));
    AssertThrow(speed_ratio > 1.0, dealii::ExcMessage("c_P exceeds c_S in a stable solid"));
    // The scan starts one step above kappa = 0, a double root of both functions; the flexural
    // mode lies above it while kH exceeds about 0.005.
    AssertThrow(length / thickness <= 1000.0,
                dealii::ExcMessage("the Rayleigh-Lamb roots are found for strips up to 1000 "
                                   "thicknesses long"));
  }

  std::vector<ModeGroup<dim>> modes_below(const double bound) const override
  {
    const double pi = dealii::numbers::PI;
    std::vector<ModeGroup<dim>> found;
    // k = 0: thickness shear (u_x = cos(n pi y / H)) and stretch (u_y likewise).
    for (const bool stretch : {false, true})
      for (unsigned int n = 1;; ++n)
      {
        const double kappa = (stretch ? speed_ratio : 1.0) * n * pi / thickness;
        if (kappa > bound)
          break;
        ModeGroup<dim> group;
        group.wavenumber = kappa;
        group.eigenvalue = kappa * kappa;
        group.direction_wavenumbers[1] = n * pi / thickness;
        group.amplitude[stretch ? 1 : 0] = 1.0;
        // u_x = cos(n pi y / H) is even about the mid-plane for even n, u_y for odd n.
        group.variant = (n % 2 == 0) == !stretch ? symmetric : antisymmetric;
        group.indices[1] = n;
        group.branch = label(group.variant, 1 + thickness_modes_below(group.variant, kappa));
        found.push_back(group);
      }
    for (unsigned int m = 1;; ++m)
    {
      const double k = 2.0 * pi * m / length;
      bool any = false;
      for (const int family : {symmetric, antisymmetric})
      {
        ScannedZeros& zeros = roots(m, family);
        const double step = step_of(m);
        zeros.scan([&](const double kappa) { return characteristic(family, k, kappa); }, bound,
                   step);
        for (std::size_t order = 0; order < zeros.zeros.size(); ++order)
        {
          const double kappa = zeros.zeros[order];
          if (kappa > bound)
            break;
          any = true;
          ModeGroup<dim> group;
          group.wavenumber = kappa;
          group.eigenvalue = kappa * kappa;
          group.multiplicity = 2;
          group.indices[0] = m;
          group.indices[1] = order;
          group.direction_wavenumbers[0] = k;
          group.variant = family;
          group.branch = label(family, order);
          found.push_back(group);
        }
      }
      // The flexural mode A0 is the lowest at every k and rises with k.
      if (!any)
        break;
    }
    return found;
  }

  void shapes(const ModeGroup<dim>& group,
              const std::vector<dealii::Point<dim>>& points,
              const std::vector<unsigned int>& components,
              Eigen::Ref<Eigen::MatrixXd> columns) const override
  {
    using complex = std::complex<double>;
    const complex i(0.0, 1.0);
    const double b = 0.5 * thickness;
    if (group.indices[0] == 0)
    {
      for (std::size_t j = 0; j < points.size(); ++j)
        columns(j, 0) = group.amplitude[components.empty() ? 0 : components[j]] *
                        std::cos(group.direction_wavenumbers[1] * points[j][1]);
      return;
    }
    const double k = group.direction_wavenumbers[0];
    const double kappa = group.wavenumber;
    const double p2 = kappa * kappa / (speed_ratio * speed_ratio) - k * k;
    const double q2 = kappa * kappa - k * k;
    const bool even = group.variant == symmetric;
    // The stress-free rows at y' = b on the potentials' amplitudes (A, B): symmetric
    // f = A cos(py'), g = B sin(qy') / q; antisymmetric f = A sin(py') / p, g = B cos(qy').
    const double cp = cosine_of(p2, b), sp = sine_over(p2, b);
    const double cq = cosine_of(q2, b), sq = sine_over(q2, b);
    complex m11, m12, m21, m22;
    if (even)
    {
      m11 = -2.0 * i * k * p2 * sp;
      m12 = (k * k - q2) * sq;
      m21 = -(q2 - k * k) * cp;
      m22 = -2.0 * i * k * cq;
    }
    else
    {
      m11 = 2.0 * i * k * cp;
      m12 = (k * k - q2) * cq;
      m21 = -(q2 - k * k) * sp;
      m22 = 2.0 * i * k * q2 * sq;
    }
    const bool first_row = std::norm(m11) + std::norm(m12) >= std::norm(m21) + std::norm(m22);
    const complex A = first_row ? m12 : m22, B = first_row ? -m11 : -m21;
    for (std::size_t j = 0; j < points.size(); ++j)
    {
      const double y = points[j][1] - b;
      const double cpy = cosine_of(p2, y), spy = sine_over(p2, y);
      const double cqy = cosine_of(q2, y), sqy = sine_over(q2, y);
      complex u;
      const unsigned int component = components.empty() ? 0 : components[j];
      if (even)
        u = component == 0 ? i * k * A * cpy + B * cqy : -p2 * A * spy - i * k * B * sqy;
      else
        u = component == 0 ? i * k * A * spy - q2 * B * sqy : A * cpy - i * k * B * cqy;
      const complex wave = u * std::exp(i * k * points[j][0]);
      columns(j, 0) = wave.real();
      columns(j, 1) = wave.imag();
    }
  }

  std::vector<bool> resolved_by(const ModeGroup<dim>& group,
                                const std::array<unsigned int, dim>& counts) const override
  {
    std::vector<bool> resolved(group.multiplicity);
    const unsigned int twice = 2 * group.indices[0];
    resolved[0] = twice <= counts[0];
    if (group.multiplicity == 2)
      resolved[1] = twice < counts[0];
    return resolved;
  }

  double volume() const override { return length * thickness; }
  double modes_per_scalar_mode() const override { return 2.0; }
  double largest_speed_ratio() const override { return speed_ratio; }
  unsigned int n_rigid_modes() const override { return 2; }

  Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                    const std::vector<unsigned int>& components) const override
  {
    Eigen::MatrixXd shapes = Eigen::MatrixXd::Zero(points.size(), 2);
    for (std::size_t j = 0; j < points.size(); ++j)
      shapes(j, components.empty() ? 0 : components[j]) = 1.0;
    return shapes;
  }

  /// The family's Rayleigh-Lamb function at wavenumber k and kappa = omega / c_S.
  double characteristic(const int family, const double k, const double kappa) const
  {
    const double b = 0.5 * thickness;
    const double p2 = kappa * kappa / (speed_ratio * speed_ratio) - k * k;
    const double q2 = kappa * kappa - k * k;
    const double cp = cosine_of(p2, b), sp = sine_over(p2, b);
    const double cq = cosine_of(q2, b), sq = sine_over(q2, b);
    const double shear = (q2 - k * k) * (q2 - k * k);
    if (family == symmetric)
      return shear * cp * sq + 4.0 * k * k * p2 * sp * cq;
    return 4.0 * k * k * q2 * cp * sq + shear * sp * cq;
  }

private:
  static std::string label(const int family, const unsigned int order)
  {
    return (family == symmetric ? "S" : "A") + std::to_string(order);
  }

  /// How many thickness modes of the family lie below kappa at k = 0.
  unsigned int thickness_modes_below(const int family, const double kappa) const
  {
    const double pi = dealii::numbers::PI;
    unsigned int count = 0;
    for (const bool stretch : {false, true})
      for (unsigned int n = 1; (stretch ? speed_ratio : 1.0) * n * pi / thickness < kappa; ++n)
        count += ((n % 2 == 0) == !stretch ? symmetric : antisymmetric) == family;
    return count;
  }

  double step_of(const unsigned int m) const
  {
    const double pi = dealii::numbers::PI;
    return std::min(2.0 * pi * m / length, pi / thickness) / steps_per_interval;
  }

  ScannedZeros& roots(const unsigned int m, const int family) const
  {
    const auto key = std::make_pair(m, family);
    auto found = scanned.find(key);
    if (found == scanned.end())
    {
      const double start = step_of(m);
      const double k = 2.0 * dealii::numbers::PI * m / length;
      found = scanned.emplace(key, ScannedZeros(start, characteristic(family, k, start))).first;
    }
    return found->second;
  }

  double length, thickness, speed_ratio;
  mutable std::map<std::pair<unsigned int, int>, ScannedZeros> scanned;
};
} // namespace

template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_lamb_modes(const double length, const double thickness, const double speed_ratio)
{
  return std::make_unique<LambModes<dim>>(length, thickness, speed_ratio);
}

template std::unique_ptr<ModeFamily<1>> make_lamb_modes<1>(double, double, double);
template std::unique_ptr<ModeFamily<2>> make_lamb_modes<2>(double, double, double);
template std::unique_ptr<ModeFamily<3>> make_lamb_modes<3>(double, double, double);
} // namespace sphfem

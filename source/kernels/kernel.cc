#include <sphfem/core/integer_power.h>
#include <sphfem/kernels/kernel.h>

#include <deal.II/base/exceptions.h>

#include <array>
#include <cmath>
#include <functional>
#include <map>

namespace sphfem
{
double Kernel::volume_scale(const double h) const
{
  return dimension == 1 ? h : dimension == 2 ? h * h : h * h * h;
}

double Kernel::value(const double r, const double h) const
{
  return radial(r, h).value;
}

double Kernel::first_derivative(const double r, const double h) const
{
  return radial(r, h).first;
}

double Kernel::second_derivative(const double r, const double h) const
{
  return radial(r, h).second;
}

Kernel::Radial Kernel::radial(const double r, const double h) const
{
  Radial w;
  radial(&r, 1, h, &w.value, &w.first, &w.second);
  return w;
}

namespace
{
const double pi = std::acos(-1.0);

/// sigma_1, sigma_2 or sigma_3.
double by_dimension(const unsigned int dimension,
                    const double sigma_1,
                    const double sigma_2,
                    const double sigma_3)
{
  return dimension == 1 ? sigma_1 : dimension == 2 ? sigma_2 : sigma_3;
}

/// A kernel whose shape functions the compiler sees: Kernel::radial over a neighbourhood with
/// them inlined, W = sigma_d / h^d f(q) and its derivatives. Shape has f(q), f'(q) and f''(q)
/// for 0 <= q < support_factor() as public members shape, shape_first_derivative and
/// shape_second_derivative.
template <class Shape>
class InlinedKernel : public Kernel
{
public:
  using Kernel::Kernel;
  using Kernel::radial;
  void radial(const double* r,
              const unsigned int n,
              const double h,
              double* value,
              double* first,
              double* second) const final
  {
    const Shape& shape = static_cast<const Shape&>(*this);
    const double support = shape.Shape::support_factor();
    const double scale = shape.Shape::normalisation();
    const double volume = volume_scale(h);
    const double of_value = scale / volume, of_first = scale / (volume * h),
                 of_second = scale / (volume * h * h);
    for (unsigned int j = 0; j < n; ++j)
    {
      const double q = r[j] / h;
      if (!(q < support))
      {
        value[j] = first[j] = second[j] = 0.0;
        continue;
      }
      value[j] = of_value * shape.Shape::shape(q);
      first[j] = of_first * shape.Shape::shape_first_derivative(q);
      second[j] = of_second * shape.Shape::shape_second_derivative(q);
    }
  }
};

/// Monaghan's cubic B-spline, support 2h.
class CubicSplineKernel : public InlinedKernel<CubicSplineKernel>
{
public:
  using InlinedKernel::InlinedKernel;
  double support_factor() const override { return 2.0; }
  double normalisation() const override
  {
    return by_dimension(dimension, 2.0 / 3.0, 10.0 / (7.0 * pi), 1.0 / pi);
  }
  std::string name() const override { return "cubic-spline"; }

  double shape(const double q) const
  {
    return q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * integer_power(2.0 - q, 3);
  }
  double shape_first_derivative(const double q) const
  {
    return q < 1.0 ? -3.0 * q + 2.25 * q * q : -0.75 * ((2.0 - q) * (2.0 - q));
  }
  double shape_second_derivative(const double q) const
  {
    return q < 1.0 ? -3.0 + 4.5 * q : 1.5 * (2.0 - q);
  }
};

/// The quintic spline of Morris, support 3h: sum of c_k (k - q)^5 over the positive terms.
class QuinticSplineKernel : public InlinedKernel<QuinticSplineKernel>
{
public:
  using InlinedKernel::InlinedKernel;
  double support_factor() const override { return 3.0; }
  double normalisation() const override
  {
    return by_dimension(dimension, 1.0 / 120.0, 7.0 / (478.0 * pi), 1.0 / (120.0 * pi));
  }
  std::string name() const override { return "quintic-spline"; }

  double shape(const double q) const { return sum(q, 0); }
  double shape_first_derivative(const double q) const { return sum(q, 1); }
  double shape_second_derivative(const double q) const { return sum(q, 2); }

private:
  /// The d-th derivative of sum_k c_k (k - q)_+^5.
  static double sum(const double q, const unsigned int d)
  {
    const double weights[] = {15.0, -6.0, 1.0}; // for k = 1, 2, 3
    const double factor[] = {1.0, -5.0, 20.0};  // d/dq^d (k - q)^5 = factor (k - q)^(5 - d)
    double result = 0.0;
    for (unsigned int k = 1; k <= 3; ++k)
      if (q < k)
        result += weights[k - 1] * factor[d] * integer_power(k - q, 5 - d);
    return result;
  }
};

/// Wendland's functions f(q) = (1 - q/2)^k P(q) on q < 2 (the 1D forms in 1D, the 2D/3D forms
/// otherwise: a different k and P).
class WendlandKernel : public InlinedKernel<WendlandKernel>
{
public:
  WendlandKernel(const unsigned int dimension,
                 std::string name,
                 const unsigned int k,
                 std::vector<double> p,
                 const double sigma)
    : InlinedKernel(dimension)
    , kernel_name(std::move(name))
    , k(k)
    , p(std::move(p))
    , sigma(sigma)
  {
  }
  double support_factor() const override { return 2.0; }
  double normalisation() const override { return sigma; }
  std::string name() const override { return kernel_name; }

  // With s = 1 - q/2: f = s^k P, f' = s^k P' - (k/2) s^(k-1) P,
  // f'' = s^k P'' - k s^(k-1) P' + k (k-1)/4 s^(k-2) P.
  double shape(const double q) const { return integer_power(s(q), k) * polynomial(q, 0); }
  double shape_first_derivative(const double q) const
  {
    return integer_power(s(q), k) * polynomial(q, 1) -
           0.5 * k * integer_power(s(q), k - 1) * polynomial(q, 0);
  }
  double shape_second_derivative(const double q) const
  {
    return integer_power(s(q), k) * polynomial(q, 2) -
           k * integer_power(s(q), k - 1) * polynomial(q, 1) +
           0.25 * k * (k - 1) * integer_power(s(q), k - 2) * polynomial(q, 0);
  }

private:
  static double s(const double q) { return 1.0 - 0.5 * q; }

  /// The d-th derivative of P(q) = sum_n p[n] q^n.
  double polynomial(const double q, const unsigned int d) const
  {
    double result = 0.0;
    for (unsigned int n = d; n < p.size(); ++n)
    {
      double coefficient = p[n];
      for (unsigned int i = 0; i < d; ++i)
        coefficient *= n - i;
      result += coefficient * integer_power(q, n - d);
    }
    return result;
  }

  std::string kernel_name;
  unsigned int k;
  std::vector<double> p;
  double sigma;
};

/// exp(-q^2), truncated at q = 3 (its mass there falls short of one by erfc(3) = 2.2e-5).
class GaussianKernel : public InlinedKernel<GaussianKernel>
{
public:
  using InlinedKernel::InlinedKernel;
  double support_factor() const override { return 3.0; }
  double normalisation() const override
  {
    return by_dimension(dimension, 1.0 / std::sqrt(pi), 1.0 / pi, 1.0 / (pi * std::sqrt(pi)));
  }
  std::string name() const override { return "gaussian"; }

  double shape(const double q) const { return std::exp(-q * q); }
  double shape_first_derivative(const double q) const { return -2.0 * q * std::exp(-q * q); }
  double shape_second_derivative(const double q) const
  {
    return (4.0 * q * q - 2.0) * std::exp(-q * q);
  }
};

using KernelFactory = std::function<std::unique_ptr<Kernel>(unsigned int dimension)>;

/// The Wendland function of smoothness C^(2s): its 1D form in 1D, its 2D/3D form otherwise.
KernelFactory wendland(const std::string& name,
                       const std::pair<unsigned int, std::vector<double>>& form_1d,
                       const double sigma_1d,
                       const std::pair<unsigned int, std::vector<double>>& form_3d,
                       const double sigma_2,
                       const double sigma_3)
{
  return [=](const unsigned int dimension) {
    const auto& form = dimension == 1 ? form_1d : form_3d;
    const double sigma = by_dimension(dimension, sigma_1d, sigma_2, sigma_3);
    return std::make_unique<WendlandKernel>(dimension, name, form.first, form.second, sigma);
  };
}

template <class KernelClass>
KernelFactory plain()
{
  return [](const unsigned int dimension) { return std::make_unique<KernelClass>(dimension); };
}

const std::map<std::string, KernelFactory>& kernel_factories()
{
  static const std::map<std::string, KernelFactory> factories = {
      {"cubic-spline", plain<CubicSplineKernel>()},
      {"quintic-spline", plain<QuinticSplineKernel>()},
      {"wendland-c2", wendland("wendland-c2", {3, {1.0, 1.5}}, 5.0 / 8.0, {4, {1.0, 2.0}},
                               7.0 / (4.0 * pi), 21.0 / (16.0 * pi))},
      {"wendland-c4",
       wendland("wendland-c4", {5, {1.0, 2.5, 2.0}}, 3.0 / 4.0, {6, {1.0, 3.0, 35.0 / 12.0}},
                9.0 / (4.0 * pi), 495.0 / (256.0 * pi))},
      {"wendland-c6",
       wendland("wendland-c6", {7, {1.0, 3.5, 19.0 / 4.0, 21.0 / 8.0}}, 55.0 / 64.0,
                {8, {1.0, 4.0, 25.0 / 4.0, 4.0}}, 39.0 / (14.0 * pi), 1365.0 / (512.0 * pi))},
      {"gaussian", plain<GaussianKernel>()}};
  return factories;
}
} // namespace

std::string kernel_names()
{
  // In the order of formulas section 2, not alphabetically.
  return "cubic-spline|quintic-spline|wendland-c2|wendland-c4|wendland-c6|gaussian";
}

std::unique_ptr<Kernel> create_kernel(const std::string& name, const unsigned int dimension)
{
  const auto factory = kernel_factories().find(name);
  AssertThrow(factory != kernel_factories().end(),
              dealii::ExcMessage("no kernel named '" + name + "'"));
  AssertThrow(dimension >= 1 && dimension <= 3,
              dealii::ExcMessage("kernels exist in 1, 2 and 3 dimensions"));
  return factory->second(dimension);
}
} // namespace sphfem

#include <sphfem/kernels/kernel.h>

#include <deal.II/base/exceptions.h>

#include <cmath>
#include <functional>
#include <map>

namespace sphfem
{
double Kernel::value(const double r, const double h) const
{
  const double q = r / h;
  return q < support_factor() ? normalisation() / h * shape(q) : 0.0;
}

double Kernel::first_derivative(const double r, const double h) const
{
  const double q = r / h;
  return q < support_factor() ? normalisation() / (h * h) * shape_first_derivative(q) : 0.0;
}

double Kernel::second_derivative(const double r, const double h) const
{
  const double q = r / h;
  return q < support_factor() ? normalisation() / (h * h * h) * shape_second_derivative(q) : 0.0;
}

namespace
{
/// Monaghan's cubic B-spline, support 2h.
class CubicSplineKernel : public Kernel
{
public:
  double support_factor() const override { return 2.0; }
  double normalisation() const override { return 2.0 / 3.0; }
  std::string name() const override { return "cubic-spline"; }

protected:
  double shape(const double q) const override
  {
    return q < 1.0 ? 1.0 - 1.5 * q * q + 0.75 * q * q * q : 0.25 * std::pow(2.0 - q, 3);
  }
  double shape_first_derivative(const double q) const override
  {
    return q < 1.0 ? -3.0 * q + 2.25 * q * q : -0.75 * std::pow(2.0 - q, 2);
  }
  double shape_second_derivative(const double q) const override
  {
    return q < 1.0 ? -3.0 + 4.5 * q : 1.5 * (2.0 - q);
  }
};

/// The quintic spline of Morris, support 3h: sum of c_k (k - q)^5 over the positive terms.
class QuinticSplineKernel : public Kernel
{
public:
  double support_factor() const override { return 3.0; }
  double normalisation() const override { return 1.0 / 120.0; }
  std::string name() const override { return "quintic-spline"; }

protected:
  double shape(const double q) const override { return sum(q, 0); }
  double shape_first_derivative(const double q) const override { return sum(q, 1); }
  double shape_second_derivative(const double q) const override { return sum(q, 2); }

private:
  /// The d-th derivative of sum_k c_k (k - q)_+^5.
  static double sum(const double q, const unsigned int d)
  {
    const double weights[] = {15.0, -6.0, 1.0}; // for k = 1, 2, 3
    const double factor[] = {1.0, -5.0, 20.0};  // d/dq^d (k - q)^5 = factor (k - q)^(5 - d)
    double result = 0.0;
    for (unsigned int k = 1; k <= 3; ++k)
      if (q < k)
        result += weights[k - 1] * factor[d] * std::pow(k - q, 5 - d);
    return result;
  }
};

/// Wendland's functions in their 1D forms, f(q) = (1 - q/2)^k P(q) on q < 2.
class WendlandKernel : public Kernel
{
public:
  WendlandKernel(std::string name, const unsigned int k, std::vector<double> p, const double sigma)
    : kernel_name(std::move(name))
    , k(k)
    , p(std::move(p))
    , sigma(sigma)
  {
  }
  double support_factor() const override { return 2.0; }
  double normalisation() const override { return sigma; }
  std::string name() const override { return kernel_name; }

protected:
  // With s = 1 - q/2: f = s^k P, f' = s^k P' - (k/2) s^(k-1) P,
  // f'' = s^k P'' - k s^(k-1) P' + k (k-1)/4 s^(k-2) P.
  double shape(const double q) const override { return std::pow(s(q), k) * polynomial(q, 0); }
  double shape_first_derivative(const double q) const override
  {
    return std::pow(s(q), k) * polynomial(q, 1) -
           0.5 * k * std::pow(s(q), k - 1) * polynomial(q, 0);
  }
  double shape_second_derivative(const double q) const override
  {
    return std::pow(s(q), k) * polynomial(q, 2) - k * std::pow(s(q), k - 1) * polynomial(q, 1) +
           0.25 * k * (k - 1) * std::pow(s(q), k - 2) * polynomial(q, 0);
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
      result += coefficient * std::pow(q, n - d);
    }
    return result;
  }

  std::string kernel_name;
  unsigned int k;
  std::vector<double> p;
  double sigma;
};

/// exp(-q^2), truncated at q = 3 (its mass there falls short of one by erfc(3) = 2.2e-5).
class GaussianKernel : public Kernel
{
public:
  double support_factor() const override { return 3.0; }
  double normalisation() const override { return 1.0 / std::sqrt(std::acos(-1.0)); }
  std::string name() const override { return "gaussian"; }

protected:
  double shape(const double q) const override { return std::exp(-q * q); }
  double shape_first_derivative(const double q) const override
  {
    return -2.0 * q * std::exp(-q * q);
  }
  double shape_second_derivative(const double q) const override
  {
    return (4.0 * q * q - 2.0) * std::exp(-q * q);
  }
};

const std::map<std::string, std::function<std::unique_ptr<Kernel>()>>& kernel_factories()
{
  static const std::map<std::string, std::function<std::unique_ptr<Kernel>()>> factories = {
      {"cubic-spline", [] { return std::make_unique<CubicSplineKernel>(); }},
      {"quintic-spline", [] { return std::make_unique<QuinticSplineKernel>(); }},
      {"wendland-c2",
       [] {
         return std::make_unique<WendlandKernel>("wendland-c2", 3, std::vector<double>{1.0, 1.5},
                                                 5.0 / 8.0);
       }},
      {"wendland-c4",
       [] {
         return std::make_unique<WendlandKernel>("wendland-c4", 5,
                                                 std::vector<double>{1.0, 2.5, 2.0}, 3.0 / 4.0);
       }},
      {"wendland-c6",
       [] {
         return std::make_unique<WendlandKernel>(
             "wendland-c6", 7, std::vector<double>{1.0, 3.5, 19.0 / 4.0, 21.0 / 8.0}, 55.0 / 64.0);
       }},
      {"gaussian", [] { return std::make_unique<GaussianKernel>(); }}};
  return factories;
}
} // namespace

std::string kernel_names()
{
  // In the order of formulas section 2, not alphabetically.
  return "cubic-spline|quintic-spline|wendland-c2|wendland-c4|wendland-c6|gaussian";
}

std::unique_ptr<Kernel> create_kernel(const std::string& name)
{
  const auto factory = kernel_factories().find(name);
  AssertThrow(factory != kernel_factories().end(),
              dealii::ExcMessage("no kernel named '" + name + "'"));
  return factory->second();
}
} // namespace sphfem

#pragma once

#include <memory>
#include <string>
#include <vector>

namespace sphfem
{
/// A 1D smoothing kernel W(r; h) = (sigma / h) f(|r| / h) with compact support (formulas
/// section 2; the normalisation constants are the 1D ones).
class Kernel
{
public:
  virtual ~Kernel() = default;

  /// W, dW/dr and d2W/dr2 at distance r >= 0 for smoothing length h.
  double value(double r, double h) const;
  double first_derivative(double r, double h) const;
  double second_derivative(double r, double h) const;

  /// W vanishes for r >= support_factor() h.
  virtual double support_factor() const = 0;

  /// The 1D normalisation sigma (W = sigma / h f(q)).
  virtual double normalisation() const = 0;

  virtual std::string name() const = 0;

protected:
  /// The shape f(q) and its derivatives for 0 <= q < support_factor().
  virtual double shape(double q) const = 0;
  virtual double shape_first_derivative(double q) const = 0;
  virtual double shape_second_derivative(double q) const = 0;
};

/// "cubic-spline|quintic-spline|wendland-c2|wendland-c4|wendland-c6|gaussian".
std::string kernel_names();

/// The kernel of that name (one of kernel_names()).
std::unique_ptr<Kernel> create_kernel(const std::string& name);
} // namespace sphfem

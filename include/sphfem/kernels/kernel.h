#pragma once

#include <memory>
#include <string>
#include <vector>

namespace sphfem
{
/// A smoothing kernel W(r; h) = (sigma_d / h^d) f(|r| / h) in d = 1, 2 or 3 dimensions, with
/// compact support (formulas section 2): its integral over the d-dimensional space is one.
class Kernel
{
public:
  explicit Kernel(unsigned int dimension)
    : dimension(dimension)
  {
  }
  virtual ~Kernel() = default;

  /// W, dW/dr and d2W/dr2 at distance r >= 0 for smoothing length h (the radial profile; the
  /// gradient and the Hessian follow from them, formulas section 9).
  double value(double r, double h) const;
  double first_derivative(double r, double h) const;
  double second_derivative(double r, double h) const;

  /// The three at once, for one dispatch per neighbour.
  struct Radial
  {
    double value, first, second;
  };
  Radial radial(double r, double h) const;

  /// The same at r[j] for j < n, into value[j], first[j] and second[j]: one dispatch for a
  /// whole neighbourhood, the shape inlined and its factors sigma_d / h^d computed once.
  virtual void radial(const double* r,
                      unsigned int n,
                      double h,
                      double* value,
                      double* first,
                      double* second) const = 0;

  /// W vanishes for r >= support_factor() h.
  virtual double support_factor() const = 0;

  /// sigma_d (W = sigma_d / h^d f(q)) in this kernel's dimension.
  virtual double normalisation() const = 0;

  /// d, the dimension the kernel is normalised in.
  const unsigned int dimension;

  virtual std::string name() const = 0;

protected:
  /// h^d.
  double volume_scale(double h) const;
};

/// "cubic-spline|quintic-spline|wendland-c2|wendland-c4|wendland-c6|gaussian".
std::string kernel_names();

/// The kernel of that name (one of kernel_names()), normalised in `dimension` (1, 2 or 3);
/// the Wendland functions take their 1D form in 1D and their 2D/3D form otherwise.
std::unique_ptr<Kernel> create_kernel(const std::string& name, unsigned int dimension = 1);
} // namespace sphfem

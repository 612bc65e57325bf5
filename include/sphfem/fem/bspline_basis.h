#pragma once

#include <vector>

namespace sphfem
{
/// The B-splines N_0 .. N_{n-1} of degree p on [0, L] with a uniform open knot vector: p + 1
/// knots at each end, and every interior element boundary repeated p - k times, so that the
/// splines are C^k there (k from 0 to p - 1; k = p - 1 is the smooth space of isogeometric
/// analysis, k = 0 spans the same space as FE_Q(p)). The end functions N_0 and N_{n-1} are
/// one at their end and every other function vanishes there, so a fixed end eliminates one
/// function (formulas section 11).
class BsplineBasis
{
public:
  /// Throws std::invalid_argument for p = 0, k >= p or no element.
  BsplineBasis(unsigned int degree,
               unsigned int continuity,
               unsigned int n_elements,
               double length);

  unsigned int degree() const { return p; }
  unsigned int continuity() const { return k; }
  unsigned int n_elements() const { return elements; }
  /// (p + 1) + (elements - 1) (p - k).
  unsigned int n_functions() const;
  double element_length() const { return length / elements; }
  /// L, the right end.
  double right_end() const { return length; }
  /// The left end of element e.
  double element_start(unsigned int e) const { return e * element_length(); }

  /// The element that holds x: the last one at x = L.
  unsigned int element_of(double x) const;

  /// The element boundaries 0, h, .., L, where spline solutions are reported.
  std::vector<double> breakpoints() const;

  /// The p + 1 functions that do not vanish on element e are N_first .. N_{first + p}.
  unsigned int first_function(unsigned int e) const { return e * (p - k); }

  /// The derivatives of order 0 .. n_derivatives of N_{first_function(e) + a}, a = 0 .. p, at x
  /// in element e (its closure): derivatives[d * (p + 1) + a]. The recursion of Cox and de
  /// Boor, in the form of Piegl and Tiller, The NURBS Book (1997), algorithm A2.3.
  void evaluate(unsigned int e,
                double x,
                unsigned int n_derivatives,
                std::vector<double>& derivatives) const;

  /// The Greville abscissae, the averages of p consecutive knots: where each function has
  /// its weight, the points its coefficient is attached to.
  std::vector<double> greville_abscissae() const;

private:
  unsigned int p, k, elements;
  double length;
  std::vector<double> knots;
};
} // namespace sphfem

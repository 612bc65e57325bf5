#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/fem/bspline_basis.h>

#include <utility>
#include <vector>

namespace sphfem
{
/// The functions a spline discretisation of the bar uses: the combinations
/// B_r = sum_i C(i, r) N_i of the B-splines that satisfy the end conditions it imposes
/// strongly. A fixed end imposes u = 0, which removes its end function. With
/// `remove_outliers`, a fixed end also imposes u'' = u'''' = ... = 0 and a free end
/// u' = u''' = ... = 0, every order up to p - 1: conditions that every exact mode satisfies,
/// and that take the outlier frequencies out of the spectrum (Hiemstra, Hughes, Reali and
/// Schillinger, CMAME 387 (2021); formulas section 11). At an end with c conditions of
/// highest order m, each of the B-splines c .. m from the end becomes itself plus the
/// multiples of the outer c that satisfy the conditions, attached at its own Greville point.
struct SplineSpace
{
  /// Throws InputError where the two ends' conditions would share functions (too few
  /// elements for the degree).
  SplineSpace(const BsplineBasis& basis, bool fix_left, bool fix_right, bool remove_outliers);

  BsplineBasis basis;
  /// The number of functions B_r.
  unsigned int size = 0;
  /// contributions[i]: every (r, C(i, r)) with C(i, r) nonzero.
  std::vector<std::vector<std::pair<unsigned int, double>>> contributions;
  /// Where each B_r is attached: the Greville abscissa of a B-spline it is made of.
  std::vector<double> positions;

  /// The values (or derivatives, `order` 0 to p) of every B_r that does not vanish on element
  /// e at x: pairs (r, value).
  std::vector<std::pair<unsigned int, double>>
  evaluate(unsigned int e, double x, unsigned int order) const;
};

/// K_rs = int B_r' B_s' dx and M_rs = int B_r B_s dx, by Gauss quadrature with p + 1 points
/// per element (exact for both). With `lumped` a diagonal M: the B-splines' row sums
/// int N_i dx (positive, as the B-splines are), combined as the functions are and lumped
/// again by rows, which away from the end conditions is int B_r dx. A = K, B = M, symmetric.
MatrixPair spline_matrices(const SplineSpace& space, bool lumped);

/// int B_r dx of every function B_r, by the same quadrature.
std::vector<double> spline_integrals(const SplineSpace& space);

/// The interior rows of smooth splines (C^(p-1)) of degree p on a uniform mesh of unit
/// elements, far from the ends: stiffness[j] = K_(i,i+j) and mass[j] = M_(i,i+j), j = 0..p
/// (the rows are symmetric), the mass lumped if `lumped`; as the middle function of a long bar
/// has them.
struct SplineStencil
{
  std::vector<double> stiffness, mass;
};
SplineStencil interior_stencil(unsigned int degree, bool lumped);
} // namespace sphfem

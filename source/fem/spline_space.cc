#include <sphfem/core/input_error.h>
#include <sphfem/fem/spline_space.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <Eigen/LU>

#include <algorithm>
#include <string>

namespace sphfem
{
namespace
{
/// The derivative orders an end imposes to be zero.
std::vector<unsigned int>
constrained_orders(const unsigned int p, const bool fixed, const bool remove_outliers)
{
  std::vector<unsigned int> orders;
  if (fixed)
    orders.push_back(0);
  if (remove_outliers)
    for (unsigned int order = fixed ? 2 : 1; order + 1 <= p; order += 2)
      orders.push_back(order);
  return orders;
}

/// The combinations an end's conditions allow, as the columns of a matrix over the
/// coefficients c_0 .. c_m of its first functions (counted from the end; m is the highest
/// order, and only those m + 1 functions have such a derivative there). With c conditions,
/// column f - c (f = c .. m) is function f itself plus the multiples of the outer functions
/// 0 .. c - 1 that satisfy the conditions: each combination is one B-spline corrected near
/// the end, so that its coefficient stays the spline's value near that B-spline's Greville
/// point.
Eigen::MatrixXd allowed_coefficients(const BsplineBasis& basis,
                                     const bool right_end,
                                     const std::vector<unsigned int>& orders)
{
  const unsigned int p = basis.degree(), m = orders.back(), c = orders.size();
  const unsigned int e = right_end ? basis.n_elements() - 1 : 0;
  const double x = right_end ? basis.element_start(e) + basis.element_length() : 0.0;
  std::vector<double> values;
  basis.evaluate(e, x, m, values);
  Eigen::MatrixXd conditions(c, m + 1);
  for (unsigned int row = 0; row < c; ++row)
    for (unsigned int j = 0; j <= m; ++j)
      // Function j from the end: local index j on the first element, p - j on the last.
      conditions(row, j) = values[orders[row] * (p + 1) + (right_end ? p - j : j)];
  // An order-r row scales like h^-r: each row to unit maximum first, or the LU's rank
  // threshold would see the low orders as zero (at p = 8 the rows span 16 decades).
  for (unsigned int row = 0; row < c; ++row)
    conditions.row(row) /= conditions.row(row).cwiseAbs().maxCoeff();
  const Eigen::FullPivLU<Eigen::MatrixXd> outer(conditions.leftCols(c));
  Assert(outer.isInvertible(), dealii::ExcInternalError());
  Eigen::MatrixXd allowed = Eigen::MatrixXd::Zero(m + 1, m + 1 - c);
  allowed.bottomRows(m + 1 - c).setIdentity();
  allowed.topRows(c) = -outer.solve(conditions.rightCols(m + 1 - c));
  return allowed;
}
} // namespace

SplineSpace::SplineSpace(const BsplineBasis& basis,
                         const bool fix_left,
                         const bool fix_right,
                         const bool remove_outliers)
  : basis(basis)
  , contributions(basis.n_functions())
{
  const unsigned int p = basis.degree(), n = basis.n_functions();
  const std::vector<unsigned int> left = constrained_orders(p, fix_left, remove_outliers),
                                  right = constrained_orders(p, fix_right, remove_outliers);
  // The functions each end's conditions involve: 0 .. m from that end.
  const unsigned int left_count = left.empty() ? 0 : left.back() + 1,
                     right_count = right.empty() ? 0 : right.back() + 1;
  if (left_count + right_count > n)
    throw InputError("B-splines of degree " + std::to_string(p) + " on " +
                     std::to_string(basis.n_elements()) +
                     " elements: too few functions for the end conditions (" + std::to_string(n) +
                     " functions, " + std::to_string(left_count + right_count) +
                     " at the ends); use more elements");
  const std::vector<double> greville = basis.greville_abscissae();
  // Each combination is attached at the Greville point of its own B-spline; the functions are
  // numbered in increasing position, the right end's innermost first.
  const auto add_end = [&](const std::vector<unsigned int>& orders, const bool right_end) {
    if (orders.empty())
      return;
    const Eigen::MatrixXd allowed = allowed_coefficients(basis, right_end, orders);
    for (unsigned int k = 0; k < allowed.cols(); ++k)
    {
      const unsigned int column = right_end ? allowed.cols() - 1 - k : k;
      for (unsigned int j = 0; j < allowed.rows(); ++j)
        if (allowed(j, column) != 0.0)
          contributions[right_end ? n - 1 - j : j].emplace_back(size, allowed(j, column));
      const unsigned int own = orders.size() + column;
      positions.push_back(greville[right_end ? n - 1 - own : own]);
      ++size;
    }
  };
  add_end(left, false);
  for (unsigned int i = left_count; i + right_count < n; ++i)
  {
    contributions[i].emplace_back(size++, 1.0);
    positions.push_back(greville[i]);
  }
  add_end(right, true);
}

std::vector<std::pair<unsigned int, double>>
SplineSpace::evaluate(const unsigned int e, const double x, const unsigned int order) const
{
  const unsigned int p = basis.degree();
  std::vector<double> values;
  basis.evaluate(e, x, order, values);
  std::vector<std::pair<unsigned int, double>> result;
  for (unsigned int a = 0; a <= p; ++a)
    for (const auto& [r, c] : contributions[basis.first_function(e) + a])
    {
      const double value = c * values[order * (p + 1) + a];
      auto same = std::find_if(result.begin(), result.end(),
                               [r = r](const auto& entry) { return entry.first == r; });
      if (same == result.end())
        result.emplace_back(r, value);
      else
        same->second += value;
    }
  return result;
}

MatrixPair spline_matrices(const SplineSpace& space, const bool lumped)
{
  const BsplineBasis& basis = space.basis;
  const unsigned int p = basis.degree(), n = space.size;
  const dealii::QGauss<1> gauss(p + 1);
  const double h = basis.element_length();

  // The lumped B-spline mass, int N_i dx, before the functions are combined.
  std::vector<double> lumped_mass(basis.n_functions(), 0.0);
  std::vector<double> values;
  if (lumped)
    for (unsigned int e = 0; e < basis.n_elements(); ++e)
      for (unsigned int q = 0; q < gauss.size(); ++q)
      {
        basis.evaluate(e, basis.element_start(e) + h * gauss.point(q)[0], 0, values);
        for (unsigned int a = 0; a <= p; ++a)
          lumped_mass[basis.first_function(e) + a] += h * gauss.weight(q) * values[a];
      }

  // The pattern: every pair of functions nonzero on a common element. On the interior that is
  // the B-splines' band; the ends' combinations reach further.
  std::vector<std::vector<unsigned int>> functions_on(basis.n_elements());
  dealii::DynamicSparsityPattern dsp(n, n);
  for (unsigned int e = 0; e < basis.n_elements(); ++e)
  {
    for (unsigned int a = 0; a <= p; ++a)
      for (const auto& entry : space.contributions[basis.first_function(e) + a])
        if (std::find(functions_on[e].begin(), functions_on[e].end(), entry.first) ==
            functions_on[e].end())
          functions_on[e].push_back(entry.first);
    for (const unsigned int r : functions_on[e])
      for (const unsigned int s : functions_on[e])
        dsp.add(r, s);
  }
  MatrixPair pair;
  pair.symmetric = true;
  pair.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  pair.patterns[0]->copy_from(dsp);
  pair.A.reinit(*pair.patterns[0]);
  if (lumped)
  {
    // Diagonal: deal.II's square patterns hold the diagonal from the start.
    pair.patterns.push_back(std::make_shared<dealii::SparsityPattern>(n, n, 1));
    pair.patterns[1]->compress();
  }
  pair.B.reinit(*pair.patterns.back());

  for (unsigned int e = 0; e < basis.n_elements(); ++e)
    for (unsigned int q = 0; q < gauss.size(); ++q)
    {
      const double x = basis.element_start(e) + h * gauss.point(q)[0];
      const double weight = h * gauss.weight(q);
      const auto slopes = space.evaluate(e, x, 1);
      for (const auto& [r, slope_r] : slopes)
        for (const auto& [s, slope_s] : slopes)
          pair.A.add(r, s, weight * slope_r * slope_s);
      if (lumped)
        continue;
      const auto heights = space.evaluate(e, x, 0);
      for (const auto& [r, height_r] : heights)
        for (const auto& [s, height_s] : heights)
          pair.B.add(r, s, weight * height_r * height_s);
    }
  // Row-sum lumping of the combined lumped mass: the row of B_r sums
  // sum_i C(i, r) int N_i dx sum_s C(i, s), which is int B_r dx where no end condition acts.
  if (lumped)
    for (unsigned int i = 0; i < basis.n_functions(); ++i)
    {
      double row_sum = 0.0;
      for (const auto& entry : space.contributions[i])
        row_sum += entry.second;
      for (const auto& [r, c_r] : space.contributions[i])
        pair.B.add(r, r, c_r * lumped_mass[i] * row_sum);
    }
  return pair;
}

std::vector<double> spline_integrals(const SplineSpace& space)
{
  const BsplineBasis& basis = space.basis;
  const dealii::QGauss<1> gauss(basis.degree() + 1);
  const double h = basis.element_length();
  std::vector<double> integrals(space.size, 0.0);
  for (unsigned int e = 0; e < basis.n_elements(); ++e)
    for (unsigned int q = 0; q < gauss.size(); ++q)
      for (const auto& [r, value] :
           space.evaluate(e, basis.element_start(e) + h * gauss.point(q)[0], 0))
        integrals[r] += h * gauss.weight(q) * value;
  return integrals;
}

SplineStencil interior_stencil(const unsigned int degree, const bool lumped)
{
  // 4 (p + 1) unit elements: the middle function's support and its neighbours' lie far from
  // both ends.
  const unsigned int elements = 4 * (degree + 1);
  const SplineSpace space(BsplineBasis(degree, degree - 1, elements, elements), false, false,
                          false);
  const MatrixPair matrices = spline_matrices(space, lumped);
  const unsigned int middle = space.size / 2;
  SplineStencil stencil;
  for (unsigned int j = 0; j <= degree; ++j)
  {
    stencil.stiffness.push_back(matrices.A.el(middle, middle + j));
    stencil.mass.push_back(matrices.B.el(middle, middle + j));
  }
  return stencil;
}
} // namespace sphfem

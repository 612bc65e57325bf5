#include <sphfem/core/domain.h>
#include <sphfem/fem/spline_box.h>
#include <sphfem/fem/spline_space.h>
#include <sphfem/solvers/matrix_tools.h>

#include "tensor_indexing.h"

#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/lac/full_matrix.h>

#include <array>
#include <cmath>

namespace sphfem
{
namespace
{
using tensor_indexing::apply_along;
using tensor_indexing::flatten;
using tensor_indexing::unflatten;

/// The tensor-product splines on every B-spline of each direction (nothing eliminated):
/// values and gradients of sum_I c_I B_I.
template <int dim>
struct TensorSplines
{
  explicit TensorSplines(const std::vector<BsplineBasis>& bases)
    : bases(bases)
  {
    for (unsigned int d = 0; d < dim; ++d)
      sizes[d] = bases[d].n_functions();
  }

  unsigned int size() const
  {
    unsigned int n = 1;
    for (const unsigned int s : sizes)
      n *= s;
    return n;
  }

  /// f(I, B_I(x), grad B_I(x)) for every B_I nonzero at x.
  template <typename F>
  void for_each_function_at(const dealii::Point<dim>& x, const F& f) const
  {
    std::array<std::vector<double>, dim> values;
    std::array<unsigned int, dim> first;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const unsigned int e = bases[d].element_of(x[d]);
      bases[d].evaluate(e, x[d], 1, values[d]);
      first[d] = bases[d].first_function(e);
    }
    const unsigned int local = bases[0].degree() + 1;
    unsigned int n_local = 1;
    for (unsigned int d = 0; d < dim; ++d)
      n_local *= local;
    for (unsigned int k = 0; k < n_local; ++k)
    {
      std::array<unsigned int, dim> a, global;
      for (unsigned int d = 0, rest = k; d < dim; ++d, rest /= local)
      {
        a[d] = rest % local;
        global[d] = first[d] + a[d];
      }
      double height = 1.0;
      dealii::Tensor<1, dim> gradient;
      for (unsigned int d = 0; d < dim; ++d)
        height *= values[d][a[d]];
      for (unsigned int g = 0; g < dim; ++g)
      {
        gradient[g] = 1.0;
        for (unsigned int d = 0; d < dim; ++d)
          gradient[g] *= values[d][(d == g ? local : 0) + a[d]];
      }
      f(flatten<dim>(global, sizes), height, gradient);
    }
  }

  /// u and grad u of the coefficients at x.
  std::pair<double, dealii::Tensor<1, dim>> evaluate(const dealii::Vector<double>& coefficients,
                                                     const dealii::Point<dim>& x) const
  {
    double u = 0.0;
    dealii::Tensor<1, dim> gradient;
    for_each_function_at(
        x, [&](const unsigned int index, const double height, const dealii::Tensor<1, dim>& slope) {
          u += coefficients[index] * height;
          gradient += coefficients[index] * slope;
        });
    return {u, gradient};
  }

  /// target_I += value B_I(x) + slope . grad B_I(x), for every B_I nonzero at x.
  void add_to(dealii::Vector<double>& target,
              const dealii::Point<dim>& x,
              const double value,
              const dealii::Tensor<1, dim>& slope = {}) const
  {
    for_each_function_at(x, [&](const unsigned int index, const double height,
                                const dealii::Tensor<1, dim>& gradient) {
      target[index] += value * height + slope * gradient;
    });
  }

  std::vector<BsplineBasis> bases;
  std::array<unsigned int, dim> sizes;
};

/// Calls f(point, weight) for the Gauss points of every cell of the box, `points` per
/// direction, in the directions of `directions` (the others held at `fixed`).
template <int dim, typename F>
void for_each_point(const std::vector<BsplineBasis>& bases,
                    const unsigned int points,
                    const std::array<bool, dim>& directions,
                    const dealii::Point<dim>& fixed,
                    const F& f)
{
  const dealii::QGauss<1> rule(points);
  std::array<unsigned int, dim> counts;
  unsigned int total = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    counts[d] = directions[d] ? bases[d].n_elements() * points : 1;
    total *= counts[d];
  }
  for (unsigned int k = 0; k < total; ++k)
  {
    const std::array<unsigned int, dim> multi = unflatten<dim>(k, counts);
    dealii::Point<dim> x = fixed;
    double weight = 1.0;
    for (unsigned int d = 0; d < dim; ++d)
      if (directions[d])
      {
        const unsigned int e = multi[d] / points, q = multi[d] % points;
        const double h = bases[d].element_length();
        x[d] = bases[d].element_start(e) + h * rule.point(q)[0];
        weight *= h * rule.weight(q);
      }
    f(x, weight);
  }
}
/// Every direction.
template <int dim>
std::array<bool, dim> all_directions()
{
  std::array<bool, dim> all;
  all.fill(true);
  return all;
}

/// for_each_point() on boundary part `part` of the box (the face x_(part / 2) = 0 or L, as
/// Domain numbers them), with the outward normal's sign along its axis: f(x, weight, sign).
template <int dim, typename F>
void for_each_face_point(const std::vector<BsplineBasis>& bases,
                         const unsigned int points,
                         const Domain<dim>& box,
                         const unsigned int part,
                         const F& f)
{
  const unsigned int normal = part / 2;
  const double sign = part % 2 == 0 ? -1.0 : 1.0;
  std::array<bool, dim> along = all_directions<dim>();
  along[normal] = false;
  dealii::Point<dim> on_face;
  on_face[normal] = part % 2 == 0 ? 0.0 : box.edge_lengths[normal];
  for_each_point<dim>(
      bases, points, along, on_face,
      [&](const dealii::Point<dim>& x, const double weight) { f(x, weight, sign); });
}
} // namespace

template <int dim>
std::vector<dealii::Point<dim>> element_corners(const std::vector<BsplineBasis>& bases)
{
  std::array<std::vector<double>, dim> breakpoints;
  std::array<unsigned int, dim> counts;
  unsigned int total = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    breakpoints[d] = bases[d].breakpoints();
    counts[d] = breakpoints[d].size();
    total *= counts[d];
  }
  std::vector<dealii::Point<dim>> corners(total);
  for (unsigned int k = 0; k < total; ++k)
  {
    const std::array<unsigned int, dim> multi = unflatten<dim>(k, counts);
    for (unsigned int d = 0; d < dim; ++d)
      corners[k][d] = breakpoints[d][multi[d]];
  }
  return corners;
}

void tensor_stiffness(const std::vector<MatrixPair>& edges,
                      dealii::SparsityPattern& pattern,
                      dealii::SparseMatrix<double>& stiffness)
{
  std::vector<std::vector<const dealii::SparseMatrix<double>*>> terms(edges.size());
  for (unsigned int d = 0; d < edges.size(); ++d)
    for (unsigned int e = 0; e < edges.size(); ++e)
      terms[d].push_back(e == d ? &edges[e].A : &edges[e].B);
  sum_of_kronecker_products(terms, pattern, stiffness);
}

void tensor_mass(const std::vector<MatrixPair>& edges,
                 dealii::SparsityPattern& pattern,
                 dealii::SparseMatrix<double>& mass)
{
  std::vector<std::vector<const dealii::SparseMatrix<double>*>> term(1);
  for (const MatrixPair& edge : edges)
    term[0].push_back(&edge.B);
  sum_of_kronecker_products(term, pattern, mass);
}

template <int dim>
StaticSystem<dim> spline_box_static_system(const std::vector<BsplineBasis>& bases,
                                           const Domain<dim>& box,
                                           const StaticProblem<dim>& problem)
{
  const TensorSplines<dim> splines(bases);
  const unsigned int p = bases[0].degree(), n_full = splines.size();
  const double T = box.tension;
  const auto load = problem.make_load(box);
  const auto exact = problem.make_exact_solution(box);
  const auto exact_gradient = problem.make_exact_gradient(box);

  // The coefficients of the Dirichlet faces' functions: the exact solution interpolated at
  // the face's Greville points. Only the face's own functions are nonzero on it, and at a
  // shared edge or corner only theirs, so that the faces agree where they meet.
  std::array<bool, 2 * dim> dirichlet;
  for (unsigned int part = 0; part < 2 * dim; ++part)
    dirichlet[part] = problem.boundary[part].kind == BoundaryKind::dirichlet;
  std::vector<bool> prescribed(n_full, false);
  dealii::Vector<double> coefficients(n_full);
  std::vector<std::vector<double>> greville(dim);
  std::vector<dealii::FullMatrix<double>> inverse_collocation(dim);
  std::vector<double> values;
  for (unsigned int d = 0; d < dim; ++d)
  {
    greville[d] = bases[d].greville_abscissae();
    const unsigned int m = bases[d].n_functions();
    dealii::FullMatrix<double> collocation(m, m);
    for (unsigned int a = 0; a < m; ++a)
    {
      const unsigned int e = bases[d].element_of(greville[d][a]);
      bases[d].evaluate(e, greville[d][a], 0, values);
      for (unsigned int j = 0; j <= p; ++j)
        collocation(a, bases[d].first_function(e) + j) = values[j];
    }
    inverse_collocation[d].reinit(m, m);
    inverse_collocation[d].invert(collocation);
  }
  for (unsigned int part = 0; part < 2 * dim; ++part)
  {
    if (!dirichlet[part])
      continue;
    const unsigned int normal = part / 2, end = part % 2 == 0 ? 0 : splines.sizes[normal] - 1;
    // g at the face's Greville grid, then the 1D inverses applied direction by direction.
    std::array<unsigned int, dim> face_sizes = splines.sizes;
    face_sizes[normal] = 1;
    unsigned int n_face = 1;
    for (const unsigned int s : face_sizes)
      n_face *= s;
    dealii::Vector<double> face(n_face);
    for (unsigned int k = 0; k < n_face; ++k)
    {
      const std::array<unsigned int, dim> multi = unflatten<dim>(k, face_sizes);
      dealii::Point<dim> x;
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = d == normal ? (end == 0 ? 0.0 : box.edge_lengths[d]) : greville[d][multi[d]];
      face[k] = exact->value(x);
    }
    for (unsigned int d = 0; d < dim; ++d)
      if (d != normal)
        apply_along<dim>(d, inverse_collocation[d], face_sizes, face);
    for (unsigned int k = 0; k < n_face; ++k)
    {
      std::array<unsigned int, dim> multi = unflatten<dim>(k, face_sizes);
      multi[normal] = end;
      const unsigned int index = flatten<dim>(multi, splines.sizes);
      prescribed[index] = true;
      coefficients[index] = face[k];
    }
  }

  // K on every function: sum_k M x .. x K_k x .. x M of the directions' full spaces.
  std::vector<MatrixPair> full;
  for (unsigned int d = 0; d < dim; ++d)
    full.push_back(spline_matrices(SplineSpace(bases[d], false, false, false), false));
  dealii::SparsityPattern full_pattern;
  dealii::SparseMatrix<double> stiffness;
  tensor_stiffness(full, full_pattern, stiffness);

  // f_I = int f B_I + T int_N du/dn B_I - T (K g)_I on the free functions.
  dealii::Vector<double> rhs(n_full), lifted(n_full);
  stiffness.vmult(lifted, coefficients);
  for_each_point<dim>(bases, p + 3, all_directions<dim>(), dealii::Point<dim>(),
                      [&](const dealii::Point<dim>& x, const double weight) {
                        splines.add_to(rhs, x, weight * load->value(x));
                      });
  for (unsigned int part = 0; part < 2 * dim; ++part)
    if (!dirichlet[part])
      for_each_face_point<dim>(
          bases, p + 3, box, part,
          [&](const dealii::Point<dim>& x, const double weight, const double sign) {
            splines.add_to(rhs, x, weight * T * sign * exact_gradient->value(x, part / 2));
          });

  std::vector<unsigned int> function_of_free;
  for (unsigned int i = 0; i < n_full; ++i)
    if (!prescribed[i])
      function_of_free.push_back(i);
  StaticSystem<dim> system;
  system.system.symmetric = true;
  system.rhs.reinit(function_of_free.size());
  for (unsigned int f = 0; f < function_of_free.size(); ++f)
    system.rhs[f] = rhs[function_of_free[f]] - T * lifted[function_of_free[f]];

  // K on the free functions: per direction, those not at a Dirichlet end of that direction.
  std::vector<MatrixPair> free;
  for (unsigned int d = 0; d < dim; ++d)
    free.push_back(spline_matrices(
        SplineSpace(bases[d], dirichlet[2 * d], dirichlet[2 * d + 1], false), false));
  system.system.patterns = {std::make_shared<dealii::SparsityPattern>()};
  tensor_stiffness(free, *system.system.patterns[0], system.system.A);
  system.system.A *= T;
  AssertDimension(system.system.A.m(), function_of_free.size());

  const StaticProblem<dim> problem_copy = problem;
  const Domain<dim> box_copy = box;
  system.evaluate = [splines, problem_copy, box_copy, coefficients,
                     function_of_free](const dealii::Vector<double>& solution) {
    dealii::Vector<double> u = coefficients;
    for (unsigned int f = 0; f < function_of_free.size(); ++f)
      u[function_of_free[f]] = solution[f];
    const auto exact = problem_copy.make_exact_solution(box_copy);
    const auto gradient = problem_copy.make_exact_gradient(box_copy);
    const std::vector<BsplineBasis>& bases = splines.bases;

    StaticSolution<dim> result;
    // The values at the element corners.
    result.coordinates = element_corners<dim>(bases);
    for (const auto& x : result.coordinates)
      result.values.push_back(splines.evaluate(u, x).first);
    result.n_unknowns = splines.size();
    result.spacing = bases[0].element_length();
    result.error_max = error_norms::nodal_max(result.coordinates, result.values, *exact);
    // The L2 and H1 errors over the cells, to p + 4 points per direction as FE_Q's.
    double l2 = 0.0, h1 = 0.0;
    for_each_point<dim>(bases, bases[0].degree() + 4, all_directions<dim>(), dealii::Point<dim>(),
                        [&](const dealii::Point<dim>& x, const double weight) {
                          const auto [value, slope] = splines.evaluate(u, x);
                          const double value_error = value - exact->value(x);
                          l2 += weight * value_error * value_error;
                          for (unsigned int d = 0; d < dim; ++d)
                          {
                            const double slope_error = slope[d] - gradient->value(x, d);
                            h1 += weight * slope_error * slope_error;
                          }
                        });
    result.error_l2 = std::sqrt(l2);
    result.error_h1 = std::sqrt(h1);
    return result;
  };
  return system;
}

template <int dim>
DerivativeSample<dim> spline_box_derivatives(const std::vector<BsplineBasis>& bases,
                                             const Domain<dim>& box,
                                             const dealii::Function<dim, double>& f)
{
  const TensorSplines<dim> splines(bases);
  const unsigned int p = bases[0].degree(), n = splines.size();
  // M^-1 = M_1^-1 x .. x M_d^-1, each edge's mass on every B-spline, inverted.
  std::vector<dealii::FullMatrix<double>> inverse_mass(dim);
  for (unsigned int d = 0; d < dim; ++d)
  {
    const MatrixPair edge = spline_matrices(SplineSpace(bases[d], false, false, false), false);
    dealii::FullMatrix<double> mass(edge.B.m(), edge.B.n());
    mass.copy_from(edge.B);
    inverse_mass[d].reinit(mass.m(), mass.n());
    inverse_mass[d].invert(mass);
  }
  const auto project = [&](dealii::Vector<double> rhs) {
    for (unsigned int d = 0; d < dim; ++d)
      apply_along<dim>(d, inverse_mass[d], splines.sizes, rhs);
    return rhs;
  };
  const std::array<bool, dim> everywhere = all_directions<dim>();

  // P f, then P of each component of grad(P f), and of lap(P f) in the weak form
  // -int grad(P f) . grad B_I + int_boundary grad(P f) . n B_I.
  dealii::Vector<double> rhs(n);
  for_each_point<dim>(bases, p + 3, everywhere, dealii::Point<dim>(),
                      [&](const dealii::Point<dim>& x, const double weight) {
                        splines.add_to(rhs, x, weight * f.value(x));
                      });
  const dealii::Vector<double> projection = project(rhs);
  std::vector<dealii::Vector<double>> gradient_rhs(dim, dealii::Vector<double>(n));
  dealii::Vector<double> laplacian_rhs(n);
  for_each_point<dim>(bases, p + 3, everywhere, dealii::Point<dim>(),
                      [&](const dealii::Point<dim>& x, const double weight) {
                        const dealii::Tensor<1, dim> slope = splines.evaluate(projection, x).second;
                        for (unsigned int d = 0; d < dim; ++d)
                          splines.add_to(gradient_rhs[d], x, weight * slope[d]);
                        splines.add_to(laplacian_rhs, x, 0.0, -weight * slope);
                      });
  for (unsigned int part = 0; part < 2 * dim; ++part)
    for_each_face_point<dim>(
        bases, p + 3, box, part,
        [&](const dealii::Point<dim>& x, const double weight, const double sign) {
          splines.add_to(laplacian_rhs, x,
                         weight * sign * splines.evaluate(projection, x).second[part / 2]);
        });
  std::vector<dealii::Vector<double>> gradient;
  for (unsigned int d = 0; d < dim; ++d)
    gradient.push_back(project(gradient_rhs[d]));
  const dealii::Vector<double> laplacian = project(laplacian_rhs);

  // At the element corners; interior are those of a cell away from the boundary, as for FE_Q.
  DerivativeSample<dim> sample;
  sample.coordinates = element_corners<dim>(bases);
  for (const auto& x : sample.coordinates)
  {
    bool interior = true;
    std::array<double, dim> g;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const double h = bases[d].element_length();
      interior = interior && bases[d].n_elements() >= 3 && x[d] > 0.5 * h &&
                 x[d] < box.edge_lengths[d] - 0.5 * h;
      g[d] = splines.evaluate(gradient[d], x).first;
    }
    sample.gradient.push_back(g);
    sample.laplacian.push_back(splines.evaluate(laplacian, x).first);
    sample.interior.push_back(interior);
  }
  return sample;
}

template StaticSystem<2> spline_box_static_system(const std::vector<BsplineBasis>&,
                                                  const Domain<2>&,
                                                  const StaticProblem<2>&);
template StaticSystem<3> spline_box_static_system(const std::vector<BsplineBasis>&,
                                                  const Domain<3>&,
                                                  const StaticProblem<3>&);
template DerivativeSample<2> spline_box_derivatives(const std::vector<BsplineBasis>&,
                                                    const Domain<2>&,
                                                    const dealii::Function<2, double>&);
template DerivativeSample<3> spline_box_derivatives(const std::vector<BsplineBasis>&,
                                                    const Domain<3>&,
                                                    const dealii::Function<3, double>&);
#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template std::vector<dealii::Point<dim>> element_corners<dim>(const std::vector<BsplineBasis>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

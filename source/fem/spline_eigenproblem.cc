#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/fem/spline_box.h>
#include <sphfem/fem/spline_eigenproblem.h>
#include <sphfem/fem/spline_field_output.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "tensor_indexing.h"

#include <array>
#include <utility>

namespace sphfem
{
namespace
{
using Entries = std::vector<std::pair<unsigned int, double>>;

/// The number of functions of each direction.
template <int dim>
std::array<unsigned int, dim> sizes_of(const std::vector<SplineSpace>& spaces)
{
  std::array<unsigned int, dim> sizes;
  for (unsigned int d = 0; d < dim; ++d)
    sizes[d] = spaces[d].size;
  return sizes;
}

/// Calls f(index, product) for every tensor-product function whose factors have nonzero
/// `factors[d]` entries: the product of one entry per direction.
template <int dim, typename F>
void for_each_product(const std::array<Entries, dim>& factors,
                      const std::vector<SplineSpace>& spaces,
                      const F& f)
{
  for (const Entries& entries : factors)
    if (entries.empty())
      return;
  std::array<unsigned int, dim> position{};
  while (true)
  {
    std::array<unsigned int, dim> multi;
    double product = 1.0;
    for (unsigned int d = 0; d < dim; ++d)
    {
      multi[d] = factors[d][position[d]].first;
      product *= factors[d][position[d]].second;
    }
    f(tensor_indexing::flatten<dim>(multi, sizes_of<dim>(spaces)), product);
    unsigned int d = 0;
    while (d < dim && ++position[d] == factors[d].size())
      position[d++] = 0;
    if (d == dim)
      return;
  }
}

/// int B_r dx of every function of a direction, as pairs (r, integral).
Entries integrals(const SplineSpace& space)
{
  const std::vector<double> values = spline_integrals(space);
  Entries all;
  for (unsigned int r = 0; r < values.size(); ++r)
    all.emplace_back(r, values[r]);
  return all;
}

/// By boundary part: int_face B_I dS where `loaded_parts` holds, empty elsewhere.
template <int dim>
std::vector<dealii::Vector<double>> boundary_loads(const std::vector<SplineSpace>& spaces,
                                                   const std::vector<bool>& loaded_parts,
                                                   const unsigned int size)
{
  std::vector<dealii::Vector<double>> loads(2 * dim);
  for (unsigned int part = 0; part < 2 * dim; ++part)
  {
    if (!loaded_parts[part])
      continue;
    const unsigned int normal = part / 2;
    std::array<Entries, dim> factors;
    for (unsigned int d = 0; d < dim; ++d)
      if (d != normal)
        factors[d] = integrals(spaces[d]);
    const BsplineBasis& basis = spaces[normal].basis;
    const bool right = part % 2 == 1;
    factors[normal] = spaces[normal].evaluate(right ? basis.n_elements() - 1 : 0,
                                              right ? basis.right_end() : 0.0, 0);
    loads[part].reinit(size);
    for_each_product<dim>(factors, spaces, [&](const unsigned int index, const double value) {
      loads[part][index] += value;
    });
  }
  return loads;
}

/// DiscreteProblem::strain: du/dx_0 at the centre of every cell, the first direction fastest.
template <int dim>
void add_strain(const std::vector<SplineSpace>& spaces, DiscreteProblem<dim>& problem)
{
  std::array<unsigned int, dim> cells;
  unsigned int n_cells = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    cells[d] = spaces[d].basis.n_elements();
    n_cells *= cells[d];
  }
  SparseRowBuilder strain(n_cells, problem.size());
  for (unsigned int cell = 0; cell < n_cells; ++cell)
  {
    dealii::Point<dim> centre;
    std::array<Entries, dim> factors;
    for (unsigned int d = 0, rest = cell; d < dim; rest /= cells[d], ++d)
    {
      const BsplineBasis& basis = spaces[d].basis;
      const unsigned int e = rest % cells[d];
      centre[d] = basis.element_start(e) + 0.5 * basis.element_length();
      factors[d] = spaces[d].evaluate(e, centre[d], d == 0 ? 1 : 0);
    }
    problem.strain_points.push_back(centre);
    for_each_product<dim>(factors, spaces, [&](const unsigned int index, const double value) {
      strain.add(cell, index, value);
    });
  }
  problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  strain.build(*problem.patterns.back(), problem.strain);
}

/// The field sum_I u_I B_I at x as pairs (I, B_I(x)).
template <int dim>
Entries field_at(const std::vector<SplineSpace>& spaces, const dealii::Point<dim>& x)
{
  std::array<Entries, dim> factors;
  for (unsigned int d = 0; d < dim; ++d)
    factors[d] = spaces[d].evaluate(spaces[d].basis.element_of(x[d]), x[d], 0);
  Entries weights;
  for_each_product<dim>(factors, spaces, [&](const unsigned int index, const double value) {
    weights.emplace_back(index, value);
  });
  return weights;
}

/// The coefficients of the spline that takes `values` at the points its functions are
/// attached to (the tensor grid of each direction's positions): along every direction in turn
/// the collocation system B_r(g_a) c_r = v_a, banded and nonsingular by the theorem of
/// Schoenberg and Whitney, since every function is nonzero at its own point.
template <int dim>
dealii::Vector<double> interpolating_coefficients(const std::vector<SplineSpace>& spaces,
                                                  dealii::Vector<double> values)
{
  const std::array<unsigned int, dim> sizes = sizes_of<dim>(spaces);
  for (unsigned int d = 0; d < dim; ++d)
  {
    const SplineSpace& space = spaces[d];
    std::vector<Eigen::Triplet<double>> entries;
    for (unsigned int a = 0; a < space.size; ++a)
    {
      const double x = space.positions[a];
      for (const auto& [r, value] : space.evaluate(space.basis.element_of(x), x, 0))
        entries.emplace_back(a, r, value);
    }
    Eigen::SparseMatrix<double> collocation(space.size, space.size);
    collocation.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(collocation);
    AssertThrow(lu.info() == Eigen::Success, dealii::ExcInternalError());
    // Every line of the grid along direction d: those with index 0 there.
    Eigen::VectorXd line(space.size);
    for (unsigned int k = 0; k < values.size(); ++k)
    {
      std::array<unsigned int, dim> multi = tensor_indexing::unflatten<dim>(k, sizes);
      if (multi[d] != 0)
        continue;
      for (multi[d] = 0; multi[d] < space.size; ++multi[d])
        line[multi[d]] = values[tensor_indexing::flatten<dim>(multi, sizes)];
      const Eigen::VectorXd solved = lu.solve(line);
      for (multi[d] = 0; multi[d] < space.size; ++multi[d])
        values[tensor_indexing::flatten<dim>(multi, sizes)] = solved[multi[d]];
    }
  }
  return values;
}
} // namespace

template <int dim>
DiscreteProblem<dim> spline_eigenproblem(const std::vector<SplineSpace>& spaces,
                                         const bool lumped,
                                         const std::vector<bool>& loaded_parts,
                                         const bool with_strain)
{
  DiscreteProblem<dim> problem;
  if (dim == 1)
    static_cast<MatrixPair&>(problem) = spline_matrices(spaces[0], lumped);
  else
  {
    // The stiffness is Galerkin's whatever the mass: its Kronecker factors are the consistent
    // masses. The product of the edges' lumped masses is the row-sum lumped mass of the box's
    // B-splines before the fixed faces' functions go.
    std::vector<MatrixPair> consistent, masses;
    for (const SplineSpace& space : spaces)
    {
      consistent.push_back(spline_matrices(space, false));
      if (lumped)
        masses.push_back(spline_matrices(space, true));
    }
    problem.symmetric = true;
    problem.patterns = {std::make_shared<dealii::SparsityPattern>(),
                        std::make_shared<dealii::SparsityPattern>()};
    tensor_stiffness(consistent, *problem.patterns[0], problem.A);
    tensor_mass(lumped ? masses : consistent, *problem.patterns[1], problem.B);
  }
  const unsigned int size = problem.size();
  for (unsigned int index = 0; index < size; ++index)
  {
    dealii::Point<dim> x;
    for (unsigned int d = 0, rest = index; d < dim; rest /= spaces[d].size, ++d)
      x[d] = spaces[d].positions[rest % spaces[d].size];
    problem.coordinates.push_back(x);
  }
  problem.boundary_load = boundary_loads<dim>(spaces, loaded_parts, size);
  problem.field_output = make_spline_field_output<dim>(spaces);

  // Both keep their own copy of the spaces: the problem outlives the caller's.
  const auto shared = std::make_shared<const std::vector<SplineSpace>>(spaces);
  problem.field_at = [shared](const dealii::Point<dim>& x) { return field_at<dim>(*shared, x); };
  problem.interpolate = [shared, coordinates = problem.coordinates](
                            const std::function<double(const dealii::Point<dim>&)>& f) {
    dealii::Vector<double> values(coordinates.size());
    for (unsigned int i = 0; i < coordinates.size(); ++i)
      values[i] = f(coordinates[i]);
    return interpolating_coefficients<dim>(*shared, values);
  };
  if (with_strain)
    add_strain<dim>(spaces, problem);
  return problem;
}

template DiscreteProblem<1>
spline_eigenproblem<1>(const std::vector<SplineSpace>&, bool, const std::vector<bool>&, bool);
template DiscreteProblem<2>
spline_eigenproblem<2>(const std::vector<SplineSpace>&, bool, const std::vector<bool>&, bool);
template DiscreteProblem<3>
spline_eigenproblem<3>(const std::vector<SplineSpace>&, bool, const std::vector<bool>&, bool);
} // namespace sphfem

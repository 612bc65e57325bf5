#pragma once

#include <deal.II/base/point.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace sphfem
{
struct DistributedMatrixPair;
template <int dim>
class FieldOutput;

/// The matrices of A x = lambda B x, or of A x = b, on the free unknowns only (fixed parts of
/// the boundary already eliminated): what the solvers take, whatever the dimension.
struct MatrixPair
{
  /// Owns the patterns A and B refer to; shared so that the pair can be moved.
  std::vector<std::shared_ptr<dealii::SparsityPattern>> patterns;
  /// The whole matrices, on every rank; empty when `distributed` holds them instead.
  dealii::SparseMatrix<double> A;
  /// Empty means the identity (collocation methods).
  dealii::SparseMatrix<double> B;
  /// A and B symmetric and B positive definite: the symmetric solvers apply.
  bool symmetric = false;
  /// Under MPI, for a method that assembles in parallel: the same matrices with their rows
  /// distributed over the ranks, each rank owning a contiguous block; null otherwise.
  std::shared_ptr<const DistributedMatrixPair> distributed;
  /// An upper bound of the largest eigenvalue the method knows from its construction (for
  /// elements the largest eigenvalue of any element, Irons and Treharne); NaN if none.
  double eigenvalue_bound = std::numeric_limits<double>::quiet_NaN();

  /// The number of unknowns.
  unsigned int size() const;
  bool has_identity_mass() const;
};

/// What every method hands the harness: the matrices with lambda = (omega / c)^2 (for
/// elements A = K / (rho c^2) and B = M / rho, rho c^2 the equation's stiffness scale, T or
/// mu; for collocation A = -D2 and B = identity), and where its unknowns are. An unknown is a
/// component of the field at a point: (coordinates[i], component(i)).
template <int dim>
struct DiscreteProblem : MatrixPair
{
  /// Position of each unknown, in the order of the rows of A, on every rank.
  std::vector<dealii::Point<dim>> coordinates;
  /// The components of the field (1 for the wave equation, dim for a displacement), and the
  /// component of each unknown (empty: every unknown is component 0).
  unsigned int n_components = 1;
  std::vector<unsigned int> components;

  unsigned int component(const std::size_t unknown) const
  {
    return components.empty() ? 0 : components[unknown];
  }
  /// Writes fields given at the unknowns (mode shapes) for ParaView; null if the method has
  /// no such output.
  std::shared_ptr<const FieldOutput<dim>> field_output;
  /// By boundary part: the load that a unit outward normal derivative du/dn = 1 on that part
  /// puts on the unknowns, so that data g_p on the free parts give B u'' + A u = sum_p g_p r_p
  /// (formulas section 10). Empty for a fixed part, and for every part where the method does
  /// not provide it.
  std::vector<dealii::Vector<double>> boundary_load;
  /// The strain du/dx_0 at `strain_points` of a field of the unknowns u that carries the data
  /// g_p of `boundary_load` (fixed values zero): strain u + sum_p g_p strain_of_boundary_load[p]
  /// (an empty vector is zero). For particles their own gradient rows at every particle, fixed
  /// ones included; for elements the derivative at the centre of every cell. Empty unless
  /// asked for (Method::eigenproblem's `with_strain`), under MPI, and where the method does
  /// not provide it.
  dealii::SparseMatrix<double> strain;
  std::vector<dealii::Point<dim>> strain_points;
  std::vector<dealii::Vector<double>> strain_of_boundary_load;
  /// Where the unknowns are not the field's values at `coordinates` (the coefficients of
  /// splines): the field at a point of the domain as pairs (unknown, weight), and the unknowns
  /// of the method's interpolant of a function. Null where the unknowns are point values.
  std::function<std::vector<std::pair<unsigned int, double>>(const dealii::Point<dim>&)> field_at;
  std::function<dealii::Vector<double>(const std::function<double(const dealii::Point<dim>&)>&)>
      interpolate;
};
} // namespace sphfem

#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <memory>
#include <vector>

namespace sphfem
{
/// What every method hands the harness: the generalised eigenproblem A x = lambda B x with
/// lambda = (omega / c)^2, on the free unknowns only (fixed ends already eliminated).
/// FEM gives A = stiffness / EA and B = mass / rho_L; collocation methods give A = -D2 and
/// leave B empty, meaning the identity.
struct DiscreteProblem
{
  /// Owns the patterns A and B refer to; shared so that the problem can be moved.
  std::vector<std::shared_ptr<dealii::SparsityPattern>> patterns;
  dealii::SparseMatrix<double> A;
  dealii::SparseMatrix<double> B;
  /// Position along the bar of each unknown, in the order of the rows of A.
  std::vector<double> coordinates;
  /// A and B symmetric and B positive definite: the symmetric solvers apply.
  bool symmetric = false;

  unsigned int size() const { return coordinates.size(); }
  bool has_identity_mass() const { return B.empty(); }
};
} // namespace sphfem

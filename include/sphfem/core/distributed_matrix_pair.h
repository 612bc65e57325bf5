#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>

namespace sphfem
{
/// A and B of a MatrixPair with their rows distributed over the MPI ranks (MPI_COMM_WORLD):
/// each rank owns the contiguous block `owned` of the unknowns. B is empty for the identity.
struct DistributedMatrixPair
{
  dealii::IndexSet owned;
  dealii::TrilinosWrappers::SparseMatrix A;
  dealii::TrilinosWrappers::SparseMatrix B;
  bool identity_mass = false;
};
} // namespace sphfem

#pragma once

#include <deal.II/base/index_set.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <vector>

namespace sphfem
{
struct MatrixPair;

/// One entry of a matrix, as MPI sends it (deal.II packs it with boost serialization).
struct MatrixEntry
{
  unsigned int row;
  unsigned int column;
  double value;

  template <class Archive>
  void serialize(Archive& archive, const unsigned int)
  {
    archive& row& column& value;
  }
};

/// The entries of every rank, in rank order, on every rank (MPI_COMM_WORLD).
std::vector<MatrixEntry> all_gathered(const std::vector<MatrixEntry>& entries);

/// This rank's block of n rows, contiguous, in rank order (MPI_COMM_WORLD).
dealii::IndexSet owned_rows(unsigned int n);

/// The rows `owned` of a matrix every rank holds whole, as a distributed Trilinos matrix:
/// assembly in 1D is cheap enough to be repeated on every rank, the solvers are what is
/// distributed.
void distribute(const dealii::SparseMatrix<double>& serial,
                const dealii::IndexSet& owned,
                dealii::TrilinosWrappers::SparseMatrix& result);

/// The entries `owned` of a vector every rank holds whole.
dealii::TrilinosWrappers::MPI::Vector distribute(const dealii::Vector<double>& serial,
                                                 const dealii::IndexSet& owned);

/// A distributed vector, whole, on every rank.
dealii::Vector<double> gather(const dealii::TrilinosWrappers::MPI::Vector& distributed);

/// The pair itself if its matrices are whole on every rank; otherwise the distributed
/// matrices gathered whole on every rank (for the dense solvers, which take small problems).
MatrixPair gathered(const MatrixPair& pair);
} // namespace sphfem

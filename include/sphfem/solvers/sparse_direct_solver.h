#pragma once

namespace dealii
{
template <typename number>
class SparseMatrix;
template <typename number>
class Vector;
} // namespace dealii

namespace sphfem
{
/// x with A x = b by a sparse direct solver: UMFPACK in a serial run; under MPI the rows
/// distributed over the ranks as a Trilinos matrix and MUMPS through Amesos and deal.II's
/// TrilinosWrappers::SolverDirect, the solution gathered on every rank.
dealii::Vector<double> solve_sparse_direct(const dealii::SparseMatrix<double>& A,
                                           const dealii::Vector<double>& b);
} // namespace sphfem

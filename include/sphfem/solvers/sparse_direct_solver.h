#pragma once

namespace dealii
{
template <typename number>
class Vector;
} // namespace dealii

namespace sphfem
{
struct MatrixPair;

/// x with A x = b by a sparse direct solver, b and x whole on every rank: UMFPACK in a serial
/// run; under MPI the rows of A distributed over the ranks as a Trilinos matrix (or as the
/// method distributed them) and MUMPS through Amesos and deal.II's
/// TrilinosWrappers::SolverDirect.
dealii::Vector<double> solve_sparse_direct(const MatrixPair& system,
                                           const dealii::Vector<double>& b);
} // namespace sphfem

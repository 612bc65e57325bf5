#include <sphfem/core/parallel.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/solvers/sparse_direct_solver.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

namespace sphfem
{
dealii::Vector<double> solve_sparse_direct(const dealii::SparseMatrix<double>& A,
                                           const dealii::Vector<double>& b)
{
  dealii::Vector<double> x(b.size());
  if (parallel::n_ranks() == 1)
  {
    dealii::SparseDirectUMFPACK solver;
    solver.initialize(A);
    solver.vmult(x, b);
    return x;
  }
  const dealii::IndexSet owned = owned_rows(A.m());
  dealii::TrilinosWrappers::SparseMatrix distributed;
  distribute(A, owned, distributed);
  dealii::TrilinosWrappers::MPI::Vector rhs = distribute(b, owned), solution(owned, MPI_COMM_WORLD);
  dealii::SolverControl control;
  // MUMPS factorises the distributed matrix on all ranks (Debian's Trilinos has Amesos_Mumps;
  // Amesos_Umfpack is not built).
  dealii::TrilinosWrappers::SolverDirect solver(
      control, dealii::TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
  solver.initialize(distributed);
  solver.solve(solution, rhs);
  return gather(solution);
}
} // namespace sphfem

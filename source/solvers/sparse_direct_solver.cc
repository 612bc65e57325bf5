#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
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
dealii::Vector<double> solve_sparse_direct(const MatrixPair& system,
                                           const dealii::Vector<double>& b)
{
  dealii::Vector<double> x(b.size());
  if (parallel::n_ranks() == 1)
  {
    dealii::SparseDirectUMFPACK solver;
    solver.initialize(system.A);
    solver.vmult(x, b);
    return x;
  }
  dealii::IndexSet owned;
  dealii::TrilinosWrappers::SparseMatrix whole_rows;
  const dealii::TrilinosWrappers::SparseMatrix* distributed = &whole_rows;
  if (system.distributed)
  {
    owned = system.distributed->owned;
    distributed = &system.distributed->A;
  }
  else
  {
    owned = owned_rows(system.A.m());
    distribute(system.A, owned, whole_rows);
  }
  dealii::TrilinosWrappers::MPI::Vector rhs = distribute(b, owned), solution(owned, MPI_COMM_WORLD);
  dealii::SolverControl control;
  // MUMPS factorises the distributed matrix on all ranks (Debian's Trilinos has Amesos_Mumps;
  // Amesos_Umfpack is not built).
  dealii::TrilinosWrappers::SolverDirect solver(
      control, dealii::TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
  solver.initialize(*distributed);
  solver.solve(solution, rhs);
  return gather(solution);
}
} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/solvers/matrix_tools.h>

#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/identity_matrix.h>
#include <deal.II/lac/parpack_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

namespace sphfem
{
namespace
{
/// A - shift B (B = identity when empty), on a pattern owned by `pattern`.
void shifted_matrix(const MatrixPair& problem,
                    const double shift,
                    dealii::SparsityPattern& pattern,
                    dealii::SparseMatrix<double>& result)
{
  const unsigned int n = problem.size();
  SparseRowBuilder builder(n, n);
  for (unsigned int i = 0; i < n; ++i)
  {
    for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
      builder.add(i, entry->column(), entry->value());
    if (problem.has_identity_mass())
      builder.add(i, i, -shift);
    else
      for (auto entry = problem.B.begin(i); entry != problem.B.end(i); ++entry)
        builder.add(i, entry->column(), -shift * entry->value());
  }
  builder.build(pattern, result);
}

/// y = A x or y = B x (`mass`) for whole vectors, the matrices whole or distributed.
dealii::Vector<double>
apply(const MatrixPair& problem, const bool mass, const dealii::Vector<double>& x)
{
  if (mass && problem.has_identity_mass())
    return x;
  if (!problem.distributed)
  {
    dealii::Vector<double> y(x.size());
    (mass ? problem.B : problem.A).vmult(y, x);
    return y;
  }
  const auto& matrix = mass ? problem.distributed->B : problem.distributed->A;
  dealii::TrilinosWrappers::MPI::Vector y(problem.distributed->owned, MPI_COMM_WORLD);
  matrix.vmult(y, distribute(x, problem.distributed->owned));
  return gather(y);
}

double matrix_norm(const MatrixPair& problem, const bool mass)
{
  if (mass && problem.has_identity_mass())
    return 1.0;
  if (!problem.distributed)
    return infinity_norm(mass ? problem.B : problem.A);
  return (mass ? problem.distributed->B : problem.distributed->A).linfty_norm();
}

/// The normwise backward error ||A x - lambda B x|| / ((||A|| + |lambda| ||B||) ||x||) of the
/// pair (lambda, re + i im), infinity norms (Higham, Accuracy and Stability, section 15.5).
/// Relative to |lambda| ||B x|| alone the residual would measure the round-off of A x, which
/// grows like 1/h^2: a converged pair of 100000 linear elements shows 3e-7 that way.
double backward_error(const MatrixPair& problem,
                      const std::complex<double> lambda,
                      const dealii::Vector<double>& re,
                      const dealii::Vector<double>& im)
{
  const unsigned int n = problem.size();
  const dealii::Vector<double> a_re = apply(problem, false, re), a_im = apply(problem, false, im),
                               b_re = apply(problem, true, re), b_im = apply(problem, true, im);
  double residual = 0.0, x_norm = 0.0;
  for (unsigned int i = 0; i < n; ++i)
  {
    const std::complex<double> r =
        std::complex<double>(a_re[i], a_im[i]) - lambda * std::complex<double>(b_re[i], b_im[i]);
    residual = std::max(residual, std::abs(r));
    x_norm = std::max(x_norm, std::abs(std::complex<double>(re[i], im[i])));
  }
  return residual /
         ((matrix_norm(problem, false) + std::abs(lambda) * matrix_norm(problem, true)) * x_norm);
}
/// A start vector that no mode is orthogonal to by symmetry.
double start_component(const unsigned int i)
{
  return 1.0 + 0.1 * std::sin(1.3 * i);
}

/// deal.II's ArpackSolver with UMFPACK; returns ARPACK's eigenvectors as it stores them.
std::vector<dealii::Vector<double>> serial_arpack(const MatrixPair& problem,
                                                  const dealii::SparseMatrix<double>& shifted,
                                                  const double shift,
                                                  const unsigned int n_wanted,
                                                  const unsigned int arnoldi_vectors,
                                                  dealii::SolverControl& control,
                                                  std::vector<std::complex<double>>& values)
{
  const unsigned int n = problem.size();
  dealii::SparseDirectUMFPACK inverse;
  inverse.initialize(shifted);
  dealii::ArpackSolver::AdditionalData data(
      arnoldi_vectors, dealii::ArpackSolver::largest_magnitude, problem.symmetric);
  dealii::ArpackSolver solver(control, data);
  solver.set_shift(shift);
  std::vector<dealii::Vector<double>> vectors(n_wanted + 1, dealii::Vector<double>(n));
  dealii::Vector<double> start(n);
  for (unsigned int i = 0; i < n; ++i)
    start[i] = start_component(i);
  solver.set_initial_vector(start);
  if (problem.has_identity_mass())
    solver.solve(problem.A, dealii::IdentityMatrix(n), inverse, values, vectors, n_wanted);
  else
    solver.solve(problem.A, problem.B, inverse, values, vectors, n_wanted);
  return vectors;
}

/// (A - shift B)^-1 for PArpackSolver, which wants vmult: Amesos through SolverDirect.
class DistributedInverse
{
public:
  explicit DistributedInverse(const dealii::TrilinosWrappers::SparseMatrix& matrix)
    : solver(control)
  {
    solver.initialize(matrix);
  }
  void vmult(dealii::TrilinosWrappers::MPI::Vector& dst,
             const dealii::TrilinosWrappers::MPI::Vector& src) const
  {
    solver.solve(dst, src);
  }

private:
  dealii::SolverControl control;
  mutable dealii::TrilinosWrappers::SolverDirect solver;
};

/// The same with the rows distributed over the ranks: Trilinos matrices, PArpackSolver and
/// Amesos; the eigenvectors are gathered whole on every rank.
std::vector<dealii::Vector<double>> parallel_arpack(const MatrixPair& problem,
                                                    const double shift,
                                                    const unsigned int n_wanted,
                                                    const unsigned int arnoldi_vectors,
                                                    dealii::SolverControl& control,
                                                    std::vector<std::complex<double>>& values)
{
  const unsigned int n = problem.size();
  // Matrices every rank holds whole have their rows distributed here; a method that
  // assembled in parallel gave them distributed already.
  dealii::IndexSet owned;
  dealii::TrilinosWrappers::SparseMatrix own_a, own_b;
  const dealii::TrilinosWrappers::SparseMatrix *a = &own_a, *b = &own_b;
  if (problem.distributed)
  {
    owned = problem.distributed->owned;
    a = &problem.distributed->A;
    b = &problem.distributed->B;
  }
  else
  {
    owned = owned_rows(n);
    distribute(problem.A, owned, own_a);
    if (!problem.has_identity_mass())
      distribute(problem.B, owned, own_b);
  }
  dealii::TrilinosWrappers::SparseMatrix a_shifted;
  a_shifted.copy_from(*a);
  if (problem.has_identity_mass())
  {
    for (const auto i : owned)
      a_shifted.add(i, i, -shift);
    a_shifted.compress(dealii::VectorOperation::add);
  }
  else
    a_shifted.add(-shift, *b);
  const DistributedInverse inverse(a_shifted);

  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  typename dealii::PArpackSolver<Vector>::AdditionalData data(
      arnoldi_vectors, dealii::PArpackSolver<Vector>::largest_magnitude, problem.symmetric);
  dealii::PArpackSolver<Vector> solver(control, MPI_COMM_WORLD, data);
  solver.reinit(owned);
  solver.set_shift(shift);
  Vector start(owned, MPI_COMM_WORLD);
  for (const auto i : owned)
    start[i] = start_component(i);
  start.compress(dealii::VectorOperation::insert);
  solver.set_initial_vector(start);
  std::vector<Vector> distributed(n_wanted + 1, Vector(owned, MPI_COMM_WORLD));
  if (problem.has_identity_mass())
    solver.solve(*a, dealii::IdentityMatrix(n), inverse, values, distributed, n_wanted);
  else
    solver.solve(*a, *b, inverse, values, distributed, n_wanted);
  std::vector<dealii::Vector<double>> vectors;
  for (const auto& vector : distributed)
    vectors.push_back(gather(vector));
  return vectors;
}
} // namespace

Eigenpairs arpack_eigenpairs(const MatrixPair& problem,
                             const unsigned int n_wanted,
                             const double shift,
                             const double tolerance,
                             const double maximum_backward_error,
                             const unsigned int maximum_restarts)
{
  const unsigned int n = problem.size();
  AssertThrow(n_wanted > 0 && n_wanted + 2 < n,
              dealii::ExcMessage("ARPACK needs fewer wanted modes (" + std::to_string(n_wanted) +
                                 ") than unknowns (" + std::to_string(n) +
                                 ") minus two; use the dense solver"));

  // ARPACK wants more than 2 n + 1 Arnoldi vectors; more of them converge faster.
  const unsigned int arnoldi_vectors = std::min(n - 1, std::max(2 * n_wanted + 2, n_wanted + 40));
  dealii::SolverControl control(
      maximum_restarts > 0 ? maximum_restarts : std::max(1000u, 10 * n_wanted), tolerance);
  std::vector<std::complex<double>> values(n_wanted);
  std::vector<dealii::Vector<double>> vectors;
  if (parallel::n_ranks() == 1)
  {
    dealii::SparsityPattern pattern;
    dealii::SparseMatrix<double> shifted;
    shifted_matrix(problem, shift, pattern, shifted);
    vectors = serial_arpack(problem, shifted, shift, n_wanted, arnoldi_vectors, control, values);
  }
  else
    vectors = parallel_arpack(problem, shift, n_wanted, arnoldi_vectors, control, values);

  // Complex pairs store the real and imaginary parts of their first eigenvector in two
  // consecutive vectors; the second is the conjugate.
  Eigenpairs unsorted;
  const dealii::Vector<double> zero(n);
  for (unsigned int k = 0, column = 0; k < n_wanted; ++k)
  {
    const bool complex = values[k].imag() != 0.0;
    const bool conjugate_of_previous = complex && k > 0 && values[k] == std::conj(values[k - 1]);
    const dealii::Vector<double>& re =
        conjugate_of_previous ? vectors[column - 2] : vectors[column];
    dealii::Vector<double> im =
        complex ? (conjugate_of_previous ? vectors[column - 1] : vectors[column + 1]) : zero;
    if (conjugate_of_previous)
      im *= -1.0;
    else
      column += complex ? 2 : 1;

    const double error = backward_error(problem, values[k], re, im);
    if (!(error <= maximum_backward_error))
    {
      std::ostringstream message;
      message << "ARPACK did not converge: the eigenpair lambda = " << values[k]
              << " near the shift " << shift << " has the backward error " << error << " > "
              << maximum_backward_error << " (try more modes or the dense solver)";
      AssertThrow(false, dealii::ExcMessage(message.str()));
    }
    std::vector<std::complex<double>> vector(n);
    for (unsigned int i = 0; i < n; ++i)
      vector[i] = {re[i], im[i]};
    unsorted.values.push_back(values[k]);
    unsorted.vectors.push_back(std::move(vector));
  }

  std::vector<unsigned int> order(n_wanted);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
    return unsorted.values[a].real() < unsorted.values[b].real();
  });
  Eigenpairs pairs;
  for (const unsigned int k : order)
  {
    pairs.values.push_back(unsorted.values[k]);
    pairs.vectors.push_back(std::move(unsorted.vectors[k]));
  }
  return pairs;
}

} // namespace sphfem

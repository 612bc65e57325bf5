#include <sphfem/core/discrete_problem.h>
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
void shifted_matrix(const DiscreteProblem& problem,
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

void apply_mass(const DiscreteProblem& problem,
                dealii::Vector<double>& dst,
                const dealii::Vector<double>& src)
{
  if (problem.has_identity_mass())
    dst = src;
  else
    problem.B.vmult(dst, src);
}

/// The normwise backward error ||A x - lambda B x|| / ((||A|| + |lambda| ||B||) ||x||) of the
/// pair (lambda, re + i im), infinity norms (Higham, Accuracy and Stability, section 15.5).
/// Relative to |lambda| ||B x|| alone the residual would measure the round-off of A x, which
/// grows like 1/h^2: a converged pair of 100000 linear elements shows 3e-7 that way.
double backward_error(const DiscreteProblem& problem,
                      const std::complex<double> lambda,
                      const dealii::Vector<double>& re,
                      const dealii::Vector<double>& im)
{
  const unsigned int n = problem.size();
  dealii::Vector<double> a_re(n), a_im(n), b_re(n), b_im(n);
  problem.A.vmult(a_re, re);
  problem.A.vmult(a_im, im);
  apply_mass(problem, b_re, re);
  apply_mass(problem, b_im, im);
  double residual = 0.0, x_norm = 0.0;
  for (unsigned int i = 0; i < n; ++i)
  {
    const std::complex<double> r =
        std::complex<double>(a_re[i], a_im[i]) - lambda * std::complex<double>(b_re[i], b_im[i]);
    residual = std::max(residual, std::abs(r));
    x_norm = std::max(x_norm, std::abs(std::complex<double>(re[i], im[i])));
  }
  return residual /
         ((infinity_norm(problem.A) + std::abs(lambda) * infinity_norm(problem.B)) * x_norm);
}
/// A start vector that no mode is orthogonal to by symmetry.
double start_component(const unsigned int i)
{
  return 1.0 + 0.1 * std::sin(1.3 * i);
}

/// deal.II's ArpackSolver with UMFPACK; returns ARPACK's eigenvectors as it stores them.
std::vector<dealii::Vector<double>> serial_arpack(const DiscreteProblem& problem,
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
std::vector<dealii::Vector<double>> parallel_arpack(const DiscreteProblem& problem,
                                                    const dealii::SparseMatrix<double>& shifted,
                                                    const double shift,
                                                    const unsigned int n_wanted,
                                                    const unsigned int arnoldi_vectors,
                                                    dealii::SolverControl& control,
                                                    std::vector<std::complex<double>>& values)
{
  const unsigned int n = problem.size();
  const dealii::IndexSet owned = owned_rows(n);
  dealii::TrilinosWrappers::SparseMatrix a, b, a_shifted;
  distribute(problem.A, owned, a);
  distribute(shifted, owned, a_shifted);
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
    solver.solve(a, dealii::IdentityMatrix(n), inverse, values, distributed, n_wanted);
  else
  {
    distribute(problem.B, owned, b);
    solver.solve(a, b, inverse, values, distributed, n_wanted);
  }
  std::vector<dealii::Vector<double>> vectors;
  for (const auto& vector : distributed)
    vectors.push_back(gather(vector));
  return vectors;
}
} // namespace

Eigenpairs arpack_eigenpairs(const DiscreteProblem& problem,
                             const unsigned int n_wanted,
                             const double shift,
                             const double tolerance,
                             const double maximum_backward_error)
{
  const unsigned int n = problem.size();
  AssertThrow(n_wanted > 0 && n_wanted + 2 < n,
              dealii::ExcMessage("ARPACK needs fewer wanted modes (" + std::to_string(n_wanted) +
                                 ") than unknowns (" + std::to_string(n) +
                                 ") minus two; use the dense solver"));

  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> shifted;
  shifted_matrix(problem, shift, pattern, shifted);
  // ARPACK wants more than 2 n + 1 Arnoldi vectors; more of them converge faster.
  const unsigned int arnoldi_vectors = std::min(n - 1, std::max(2 * n_wanted + 2, n_wanted + 40));
  dealii::SolverControl control(std::max(1000u, 10 * n_wanted), tolerance);
  std::vector<std::complex<double>> values(n_wanted);
  const std::vector<dealii::Vector<double>> vectors =
      parallel::n_ranks() == 1
          ? serial_arpack(problem, shifted, shift, n_wanted, arnoldi_vectors, control, values)
          : parallel_arpack(problem, shifted, shift, n_wanted, arnoldi_vectors, control, values);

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

double eigenvalue_upper_bound(const DiscreteProblem& problem)
{
  const unsigned int n = problem.size();
  const double a_norm = infinity_norm(problem.A);
  double b_lower = std::numeric_limits<double>::max();
  if (!problem.has_identity_mass())
    for (unsigned int i = 0; i < n; ++i)
    {
      double diagonal = 0.0, off_diagonal = 0.0;
      for (auto entry = problem.B.begin(i); entry != problem.B.end(i); ++entry)
        (entry->column() == i ? diagonal : off_diagonal) += std::abs(entry->value());
      b_lower = std::min(b_lower, diagonal - off_diagonal);
    }
  if (problem.has_identity_mass())
    return a_norm;
  if (b_lower > 0.0)
    return a_norm / b_lower;

  // Power iteration on B^-1 A; the Rayleigh quotient approaches lambda_max from below.
  dealii::SparseDirectUMFPACK mass_inverse;
  mass_inverse.initialize(problem.B);
  dealii::Vector<double> x(n), y(n);
  for (unsigned int i = 0; i < n; ++i)
    x[i] = 1.0 + 0.1 * std::sin(1.3 * i);
  for (unsigned int step = 0; step < 100; ++step)
  {
    problem.A.vmult(y, x);
    mass_inverse.vmult(x, y);
    x /= x.l2_norm();
  }
  problem.A.vmult(y, x);
  const double numerator = x * y;
  problem.B.vmult(y, x);
  return 2.0 * numerator / (x * y);
}

std::complex<double> arpack_highest_eigenvalue(const DiscreteProblem& problem)
{
  // Just above every eigenvalue, the highest one is the nearest. The top of a spectrum is a
  // dense cluster (a flat maximum of the dispersion relation): the closer the shift, the
  // better 1 / (lambda - shift) separates the highest eigenvalue from its neighbours. For
  // elements on a uniform mesh the bound is within O(1/N^2) of lambda_max. Two of them,
  // because the two ends of a symmetric bar give a pair of boundary modes at the top, split
  // only by round-off (a third would reach into the cluster below). Some operators have a
  // whole cluster at the top, equal to eight digits, whose eigenvectors no Krylov space of
  // reasonable size separates: a tolerance of 1e-6 on 1 / (lambda - shift) accepts a Ritz
  // vector in it and still fixes lambda to about 1e-6 (shift - lambda) / lambda.
  const double shift = (1.0 + 1e-9) * eigenvalue_upper_bound(problem);
  const Eigenpairs top = arpack_eigenpairs(problem, 2, shift, 1e-6, 1e-5);
  return top.values.back();
}
} // namespace sphfem

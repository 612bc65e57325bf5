#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/blas_threads.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/shifted_inverse.h>

#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/identity_matrix.h>
#include <deal.II/lac/parpack_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>

namespace sphfem
{
std::mutex& arpack_iteration_mutex()
{
  static std::mutex mutex;
  return mutex;
}

double arpack_start_component(const unsigned int i, const bool scrambled)
{
  if (!scrambled)
    // No mode is orthogonal to it by symmetry.
    return 1.0 + 0.1 * std::sin(1.3 * i);
  // splitmix64 of i, the same on every rank. The smooth start is nearly orthogonal to every
  // mode that is odd about the middle of a box (the cube's (1, 1, 4)), so that a short
  // iteration from it converges to a farther eigenvalue and misses the nearer one.
  std::uint64_t z = i + 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-52 - 1.0;
}

namespace
{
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
/// P (A - shift B)^-1 with P = I - V (B V)^T, which maps the eigenvectors V found already
/// (B-orthonormal) to zero and keeps every other eigenpair: a second run then finds copies of a
/// repeated eigenvalue that the first one missed.
template <typename Inverse, typename VectorType>
class DeflatedInverse
{
public:
  DeflatedInverse(const Inverse& inverse,
                  const std::vector<VectorType>& locked,
                  const std::vector<VectorType>& locked_times_mass)
    : inverse(inverse)
    , locked(locked)
    , locked_times_mass(locked_times_mass)
  {
  }

  void vmult(VectorType& dst, const VectorType& src) const
  {
    inverse.vmult(dst, src);
    for (std::size_t k = 0; k < locked.size(); ++k)
      dst.add(-(locked_times_mass[k] * dst), locked[k]);
  }

private:
  const Inverse& inverse;
  const std::vector<VectorType>& locked;
  const std::vector<VectorType>& locked_times_mass;
};

/// deal.II's ArpackSolver with the factorisation `inverse`, optionally deflated; returns
/// ARPACK's eigenvectors as it stores them.
template <typename Inverse>
std::vector<dealii::Vector<double>> serial_arpack(const MatrixPair& problem,
                                                  const Inverse& inverse,
                                                  const double shift,
                                                  const unsigned int n_wanted,
                                                  const unsigned int arnoldi_vectors,
                                                  dealii::SolverControl& control,
                                                  std::vector<std::complex<double>>& values,
                                                  const bool scrambled_start,
                                                  const bool one_blas_thread)
{
  const unsigned int n = problem.size();
  dealii::ArpackSolver::AdditionalData data(
      arnoldi_vectors, dealii::ArpackSolver::largest_magnitude, problem.symmetric);
  dealii::ArpackSolver solver(control, data);
  solver.set_shift(shift);
  std::vector<dealii::Vector<double>> vectors(n_wanted + 1, dealii::Vector<double>(n));
  dealii::Vector<double> start(n);
  for (unsigned int i = 0; i < n; ++i)
    start[i] = arpack_start_component(i, scrambled_start);
  solver.set_initial_vector(start);
  const std::lock_guard<std::mutex> one_at_a_time(arpack_iteration_mutex());
  // Every step of the iteration is level-2 BLAS: a solve and an orthogonalisation, which a
  // second thread speeds up only with a wide factor (ShiftedInverse::solves_on_one_blas_thread).
  std::optional<BlasThreads> one_blas_thread_only;
  if (one_blas_thread)
    one_blas_thread_only.emplace(1);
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

/// The rows of A and B distributed over the ranks, as Trilinos matrices: those of a method
/// that assembled in parallel, or the rows of matrices every rank holds whole.
struct DistributedPair
{
  dealii::IndexSet owned;
  dealii::TrilinosWrappers::SparseMatrix own_a, own_b;
  const dealii::TrilinosWrappers::SparseMatrix* a = nullptr;
  const dealii::TrilinosWrappers::SparseMatrix* b = nullptr;

  explicit DistributedPair(const MatrixPair& problem)
  {
    if (problem.distributed)
    {
      owned = problem.distributed->owned;
      a = &problem.distributed->A;
      b = &problem.distributed->B;
      return;
    }
    owned = owned_rows(problem.size());
    distribute(problem.A, owned, own_a);
    if (!problem.has_identity_mass())
      distribute(problem.B, owned, own_b);
    a = &own_a;
    b = &own_b;
  }
};

/// PArpackSolver with the factorisation `inverse` (optionally deflated), the eigenvectors
/// gathered whole on every rank.
template <typename Inverse>
std::vector<dealii::Vector<double>> parallel_arpack(const MatrixPair& problem,
                                                    const DistributedPair& pair,
                                                    const Inverse& inverse,
                                                    const double shift,
                                                    const unsigned int n_wanted,
                                                    const unsigned int arnoldi_vectors,
                                                    dealii::SolverControl& control,
                                                    std::vector<std::complex<double>>& values,
                                                    const bool scrambled_start)
{
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  typename dealii::PArpackSolver<Vector>::AdditionalData data(
      arnoldi_vectors, dealii::PArpackSolver<Vector>::largest_magnitude, problem.symmetric);
  dealii::PArpackSolver<Vector> solver(control, MPI_COMM_WORLD, data);
  solver.reinit(pair.owned);
  solver.set_shift(shift);
  Vector start(pair.owned, MPI_COMM_WORLD);
  for (const auto i : pair.owned)
    start[i] = arpack_start_component(i, scrambled_start);
  start.compress(dealii::VectorOperation::insert);
  solver.set_initial_vector(start);
  std::vector<Vector> distributed(n_wanted + 1, Vector(pair.owned, MPI_COMM_WORLD));
  const BlasThreads one_blas_thread(1);
  if (problem.has_identity_mass())
    solver.solve(*pair.a, dealii::IdentityMatrix(problem.size()), inverse, values, distributed,
                 n_wanted);
  else
    solver.solve(*pair.a, *pair.b, inverse, values, distributed, n_wanted);
  std::vector<dealii::Vector<double>> vectors;
  for (const auto& vector : distributed)
    vectors.push_back(gather(vector));
  return vectors;
}

/// ARPACK's eigenvalues and eigenvectors as it stores them: complex pairs keep the real and
/// imaginary parts of their first eigenvector in two consecutive vectors, the second being the
/// conjugate. Each pair is checked by its backward error.
Eigenpairs unpack(const MatrixPair& problem,
                  const std::vector<std::complex<double>>& values,
                  const std::vector<dealii::Vector<double>>& vectors,
                  const double shift,
                  const double maximum_backward_error)
{
  const unsigned int n = problem.size();
  Eigenpairs pairs;
  const dealii::Vector<double> zero(n);
  for (unsigned int k = 0, column = 0; k < values.size(); ++k)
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
    pairs.values.push_back(values[k]);
    pairs.vectors.push_back(std::move(vector));
  }
  return pairs;
}

/// The real eigenvectors of `pairs` made B-orthonormal (Gram-Schmidt in the B inner product),
/// and B times each.
void orthonormal_basis(const MatrixPair& problem,
                       const Eigenpairs& pairs,
                       std::vector<dealii::Vector<double>>& basis,
                       std::vector<dealii::Vector<double>>& basis_times_mass)
{
  const unsigned int n = problem.size();
  basis.clear();
  basis_times_mass.clear();
  for (const auto& vector : pairs.vectors)
  {
    dealii::Vector<double> v(n);
    for (unsigned int i = 0; i < n; ++i)
      v[i] = vector[i].real();
    for (std::size_t k = 0; k < basis.size(); ++k)
      v.add(-(basis_times_mass[k] * v), basis[k]);
    dealii::Vector<double> bv = apply(problem, true, v);
    const double norm = std::sqrt(v * bv);
    if (!(norm > 0.0))
      continue;
    v /= norm;
    bv /= norm;
    basis.push_back(std::move(v));
    basis_times_mass.push_back(std::move(bv));
  }
}
/// Seconds since `start`, then `start` reset to now.
double lap(std::chrono::steady_clock::time_point& start)
{
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - start).count();
  start = now;
  return seconds;
}
} // namespace

Eigenpairs arpack_eigenpairs(const MatrixPair& problem,
                             const unsigned int n_wanted,
                             const double shift,
                             const ArpackOptions& options)
{
  const double maximum_backward_error = options.maximum_backward_error;
  const unsigned int n = problem.size();
  AssertThrow(n_wanted > 0 && n_wanted + 2 < n,
              dealii::ExcMessage("ARPACK needs fewer wanted modes (" + std::to_string(n_wanted) +
                                 ") than unknowns (" + std::to_string(n) +
                                 ") minus two; use the dense solver"));

  // ARPACK wants more than 2 n + 1 Arnoldi vectors; more of them converge faster.
  const auto arnoldi_vectors = [&](const unsigned int wanted) {
    return std::min(n - 1, options.arnoldi_vectors > 0
                               ? std::max(options.arnoldi_vectors, 2 * wanted + 2)
                               : std::max(2 * wanted + 2, wanted + 40));
  };
  const auto control = [&](const unsigned int wanted) {
    return dealii::SolverControl(options.maximum_restarts > 0 ? options.maximum_restarts
                                                              : std::max(1000u, 10 * wanted),
                                 options.tolerance);
  };

  // One factorisation of A - shift B serves every run: the first, and those deflated by the
  // eigenvectors found (for symmetric problems, whose repeated eigenvalues a Lanczos
  // iteration from one start vector may not resolve).
  // `solve`: ARPACK on the factorisation, deflated by `basis` (B-orthonormal, with B times it)
  // unless that is empty; a deflated run starts from the scrambled vector, which has a
  // component along every mode.
  using Basis = std::vector<dealii::Vector<double>>;
  std::function<Basis(unsigned int, unsigned int, dealii::SolverControl&,
                      std::vector<std::complex<double>>&, const Basis&, const Basis&)>
      solve;
  std::unique_ptr<ShiftedInverse> serial_inverse;
  std::unique_ptr<DistributedPair> pair;
  std::unique_ptr<dealii::TrilinosWrappers::SparseMatrix> shifted;
  std::unique_ptr<DistributedInverse> distributed_inverse;
  ArpackTimes times;
  auto clock = std::chrono::steady_clock::now();
  if (parallel::n_ranks() == 1)
  {
    serial_inverse = std::make_unique<ShiftedInverse>(problem, shift);
    solve = [&](const unsigned int wanted, const unsigned int vectors_used,
                dealii::SolverControl& solver_control, std::vector<std::complex<double>>& values,
                const Basis& basis, const Basis& basis_times_mass) {
      if (basis.empty())
        return serial_arpack(problem, *serial_inverse, shift, wanted, vectors_used, solver_control,
                             values, false, serial_inverse->solves_on_one_blas_thread());
      const DeflatedInverse<ShiftedInverse, dealii::Vector<double>> deflated(*serial_inverse, basis,
                                                                             basis_times_mass);
      return serial_arpack(problem, deflated, shift, wanted, vectors_used, solver_control, values,
                           true, serial_inverse->solves_on_one_blas_thread());
    };
  }
  else
  {
    pair = std::make_unique<DistributedPair>(problem);
    shifted = std::make_unique<dealii::TrilinosWrappers::SparseMatrix>();
    shifted->copy_from(*pair->a);
    if (problem.has_identity_mass())
    {
      for (const auto i : pair->owned)
        shifted->add(i, i, -shift);
      shifted->compress(dealii::VectorOperation::add);
    }
    else
      shifted->add(-shift, *pair->b);
    distributed_inverse = std::make_unique<DistributedInverse>(*shifted);
    solve = [&](const unsigned int wanted, const unsigned int vectors_used,
                dealii::SolverControl& solver_control, std::vector<std::complex<double>>& values,
                const Basis& basis, const Basis& basis_times_mass) {
      if (basis.empty())
        return parallel_arpack(problem, *pair, *distributed_inverse, shift, wanted, vectors_used,
                               solver_control, values, false);
      std::vector<dealii::TrilinosWrappers::MPI::Vector> locked, locked_times_mass;
      for (std::size_t k = 0; k < basis.size(); ++k)
      {
        locked.push_back(distribute(basis[k], pair->owned));
        locked_times_mass.push_back(distribute(basis_times_mass[k], pair->owned));
      }
      const DeflatedInverse<DistributedInverse, dealii::TrilinosWrappers::MPI::Vector> deflated(
          *distributed_inverse, locked, locked_times_mass);
      return parallel_arpack(problem, *pair, deflated, shift, wanted, vectors_used, solver_control,
                             values, true);
    };
  }

  // `probe`: a cheap run that only tells whether the deflated operator has an eigenvalue
  // nearer the shift than those found (a few Arnoldi vectors, a loose tolerance).
  const auto run = [&](const unsigned int wanted, const Eigenpairs& found, const bool probe) {
    std::vector<std::complex<double>> values(wanted);
    dealii::SolverControl solver_control =
        probe ? dealii::SolverControl(arpack_probe.restarts, arpack_probe.tolerance)
              : control(wanted);
    const unsigned int vectors_used =
        probe ? std::min(n - 1, arpack_probe.vectors) : arnoldi_vectors(wanted);
    Basis basis, basis_times_mass;
    if (!found.values.empty())
      orthonormal_basis(problem, found, basis, basis_times_mass);
    const Basis vectors =
        solve(wanted, vectors_used, solver_control, values, basis, basis_times_mass);
    return unpack(problem, values, vectors, shift, probe ? 1e-4 : maximum_backward_error);
  };

  times.factorisation = lap(clock);
  Eigenpairs found = run(n_wanted, {}, false);
  times.first_run = lap(clock);
  const auto distance = [shift](const std::complex<double> lambda) {
    return std::abs(lambda - shift);
  };
  // A probe of the operator deflated by what was found: if its eigenvalue nearest the shift is
  // nearer than the farthest found, copies of a repeated eigenvalue were missed, and a full
  // deflated run collects them.
  if (problem.symmetric && options.resolve_multiplicities)
    for (unsigned int round = 0; round < 3; ++round)
    {
      double farthest = 0.0;
      for (const auto& lambda : found.values)
        farthest = std::max(farthest, distance(lambda));
      const unsigned int extra = std::min(std::max(4u, n_wanted / 4), n - 3 - n_wanted);
      if (extra == 0 || found.values.size() + extra + 18 >= n)
        break;
      Eigenpairs probe;
      try
      {
        probe = run(1, found, true);
      }
      catch (const dealii::ExceptionBase&)
      {
        // The probe did not converge in its few steps: take the full run's word.
      }
      times.probes += lap(clock);
      // A Ritz value of the shifted inverse lies below the eigenvalue it approximates, so the
      // probe's distance is at least the true one: below the farthest found, a nearer
      // eigenvalue was certainly missed. (A copy of the farthest eigenvalue itself is not
      // missed: the n nearest are found either way.)
      if (!probe.values.empty() && !(distance(probe.values.front()) < farthest * (1 - 1e-9)))
        break;
      const Eigenpairs more = run(extra, found, false);
      times.reruns += lap(clock);
      bool missed = false;
      for (std::size_t k = 0; k < more.values.size(); ++k)
        if (distance(more.values[k]) < farthest * (1 - 1e-12))
        {
          found.values.push_back(more.values[k]);
          found.vectors.push_back(more.vectors[k]);
          missed = true;
        }
      if (!missed)
        break;
    }

  if (options.times != nullptr)
    *options.times = times;

  // The n_wanted nearest the shift, in increasing real part.
  std::vector<unsigned int> order(found.values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
    return distance(found.values[a]) < distance(found.values[b]);
  });
  order.resize(std::min<std::size_t>(order.size(), n_wanted));
  std::stable_sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
    return found.values[a].real() < found.values[b].real();
  });
  Eigenpairs pairs;
  for (const unsigned int k : order)
  {
    pairs.values.push_back(found.values[k]);
    pairs.vectors.push_back(std::move(found.vectors[k]));
  }
  return pairs;
}

} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/solvers/arpack_eigensolver.h>
#include <sphfem/solvers/blas_threads.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/highest_eigenvalue.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/shifted_inverse.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/arpack_solver.h>
#include <deal.II/lac/parpack_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_vector.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>

namespace sphfem
{
namespace
{
/// y = op(x) on this rank's block of the unknowns.
using Operator = std::function<void(const double* x, double* y)>;

/// The largest Ritz value of ARPACK's (or PARPACK's, with a communicator) implicitly restarted
/// iteration in regular mode, with its Ritz estimate: for a symmetric operator the residual
/// norm of the Ritz pair in the operator's inner product. Mode 2 (a B given) iterates on
/// B^-1 A in the B inner product; `op` must then compute B^-1 A x and `mass` B x. Taken from
/// ARPACK's work arrays when it stops, converged or not, so that an estimate exists either
/// way.
struct RitzValue
{
  std::complex<double> value;
  double estimate;
};

RitzValue largest_ritz_value(const unsigned int n_local,
                             const bool symmetric,
                             const Operator& op,
                             const Operator* mass,
                             const Operator* apply_a,
                             const MPI_Comm* communicator,
                             const unsigned int n_total,
                             const int restarts)
{
  const std::lock_guard<std::mutex> one_at_a_time(arpack_iteration_mutex());
  // Products and orthogonalisations: level-2 BLAS, for one thread.
  const BlasThreads one_blas_thread(1);
  int ido = 0, info = 1;
  char bmat[2] = {mass ? 'G' : 'I', '\0'};
  // The largest (algebraic) eigenvalue of a symmetric pair; the largest in modulus otherwise.
  char which[3] = {symmetric ? 'L' : 'L', symmetric ? 'A' : 'M', '\0'};
  int nev = 1;
  // A cluster at the top of a non-symmetric spectrum needs a larger Krylov space.
  const int ncv = std::min<int>(n_total - (symmetric ? 0 : 1), symmetric ? 24 : 60);
  int ncv_arpack = ncv;
  int n_local_int = n_local;
  unsigned int n_local_unsigned = n_local;
  unsigned int nev_unsigned = nev;
  // ARPACK's criterion: the Ritz estimate below tol |value|.
  double tol = (symmetric ? 1e-2 : 1.0) * HighestEigenvalue::relative_tolerance;
  std::vector<double> resid(n_local), v(std::size_t(n_local) * ncv), workd(3 * n_local);
  int lworkl = symmetric ? ncv * (ncv + 8) : 3 * ncv * ncv + 6 * ncv;
  std::vector<double> workl(lworkl);
  int iparam[11] = {}, ipntr[14] = {};
  iparam[0] = 1; // exact shifts
  iparam[2] = restarts;
  iparam[6] = mass ? 2 : 1;

  // A random start has a component along the highest mode, which a smooth one barely has.
  std::mt19937 generator(communicator ? 1 + dealii::Utilities::MPI::this_mpi_process(*communicator)
                                      : 1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (double& value : resid)
    value = uniform(generator);

  MPI_Fint fortran_communicator = communicator ? MPI_Comm_c2f(*communicator) : 0;
  std::vector<double> ax(n_local);
  while (true)
  {
    if (communicator)
    {
      if (symmetric)
        dealii::pdsaupd_(&fortran_communicator, &ido, bmat, &n_local_int, which, &nev, &tol,
                         resid.data(), &ncv_arpack, v.data(), &n_local_int, iparam, ipntr,
                         workd.data(), workl.data(), &lworkl, &info);
      else
        dealii::pdnaupd_(&fortran_communicator, &ido, bmat, &n_local_int, which, &nev, &tol,
                         resid.data(), &ncv_arpack, v.data(), &n_local_int, iparam, ipntr,
                         workd.data(), workl.data(), &lworkl, &info);
    }
    else if (symmetric)
      dealii::dsaupd_(&ido, bmat, &n_local_unsigned, which, &nev_unsigned, &tol, resid.data(),
                      &ncv_arpack, v.data(), &n_local_int, iparam, ipntr, workd.data(),
                      workl.data(), &lworkl, &info);
    else
      dealii::dnaupd_(&ido, bmat, &n_local_unsigned, which, &nev_unsigned, &tol, resid.data(),
                      &ncv_arpack, v.data(), &n_local_int, iparam, ipntr, workd.data(),
                      workl.data(), &lworkl, &info);

    double* x = workd.data() + ipntr[0] - 1;
    double* y = workd.data() + ipntr[1] - 1;
    if (ido == -1 || ido == 1)
    {
      op(x, y);
      // Mode 2 wants A x back in x.
      if (mass)
      {
        (*apply_a)(x, ax.data());
        std::copy(ax.begin(), ax.end(), x);
      }
    }
    else if (ido == 2)
      (*mass)(x, y);
    else
      break;
  }
  AssertThrow(info >= 0, dealii::ExcMessage("ARPACK failed with info = " + std::to_string(info) +
                                            " while looking for the highest eigenvalue"));

  // The Ritz values of the last Hessenberg matrix and their estimates.
  RitzValue best{0.0, std::numeric_limits<double>::infinity()};
  const double* real = workl.data() + ipntr[5] - 1;
  const double* imaginary = symmetric ? nullptr : workl.data() + ipntr[6] - 1;
  const double* estimates = workl.data() + (symmetric ? ipntr[6] : ipntr[7]) - 1;
  for (int k = 0; k < ncv; ++k)
  {
    const std::complex<double> value(real[k], imaginary ? imaginary[k] : 0.0);
    const bool better =
        symmetric ? value.real() > best.value.real() : std::abs(value) > std::abs(best.value);
    if (better || k == 0)
      best = {value, std::abs(estimates[k])};
  }
  return best;
}

/// (A - 0 B) pieces on whole serial matrices.
void multiply(const dealii::SparseMatrix<double>& matrix, const double* x, double* y)
{
  const unsigned int n = matrix.m();
  for (unsigned int i = 0; i < n; ++i)
  {
    double sum = 0.0;
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      sum += entry->value() * x[entry->column()];
    y[i] = sum;
  }
}

RitzValue serial_highest(const MatrixPair& problem, const int restarts)
{
  const unsigned int n = problem.size();
  if (!problem.symmetric)
  {
    AssertThrow(problem.has_identity_mass(),
                dealii::ExcMessage("a non-symmetric problem with a mass matrix"));
    const Operator op = [&](const double* x, double* y) { multiply(problem.A, x, y); };
    return largest_ritz_value(n, false, op, nullptr, nullptr, nullptr, n, restarts);
  }
  if (problem.has_identity_mass() || is_diagonal(problem.B))
  {
    // D^-1/2 A D^-1/2 y = lambda y.
    std::vector<double> scale(n, 1.0), scaled(n);
    if (!problem.has_identity_mass())
      for (unsigned int i = 0; i < n; ++i)
        scale[i] = 1.0 / std::sqrt(problem.B.el(i, i));
    const Operator op = [&](const double* x, double* y) {
      for (unsigned int i = 0; i < n; ++i)
        scaled[i] = scale[i] * x[i];
      multiply(problem.A, scaled.data(), y);
      for (unsigned int i = 0; i < n; ++i)
        y[i] *= scale[i];
    };
    return largest_ritz_value(n, true, op, nullptr, nullptr, nullptr, n, restarts);
  }
  // B^-1 by a factorisation of B (symmetric positive definite: CHOLMOD when large).
  MatrixPair mass_pair;
  mass_pair.A.reinit(problem.B.get_sparsity_pattern());
  mass_pair.A.copy_from(problem.B);
  mass_pair.symmetric = true;
  const ShiftedInverse mass_inverse(mass_pair, 0.0);
  dealii::Vector<double> in(n), out(n);
  const Operator apply_a = [&](const double* x, double* y) { multiply(problem.A, x, y); };
  const Operator mass = [&](const double* x, double* y) { multiply(problem.B, x, y); };
  const Operator op = [&](const double* x, double* y) {
    multiply(problem.A, x, in.data());
    mass_inverse.vmult(out, in);
    std::copy(out.begin(), out.end(), y);
  };
  return largest_ritz_value(n, true, op, &mass, &apply_a, nullptr, n, restarts);
}

RitzValue distributed_highest(const MatrixPair& problem, const int restarts)
{
  const DistributedMatrixPair& matrices = *problem.distributed;
  const unsigned int n_local = matrices.owned.n_elements();
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  Vector in(matrices.owned, MPI_COMM_WORLD), out(matrices.owned, MPI_COMM_WORLD),
      temporary(matrices.owned, MPI_COMM_WORLD);
  const auto load = [&](const double* x, Vector& vector) {
    std::copy(x, x + n_local, vector.begin());
  };
  const auto store = [&](const Vector& vector, double* y) {
    std::copy(vector.begin(), vector.end(), y);
  };
  const Operator apply_a = [&](const double* x, double* y) {
    load(x, in);
    matrices.A.vmult(out, in);
    store(out, y);
  };
  const MPI_Comm communicator = MPI_COMM_WORLD;
  if (matrices.identity_mass)
    return largest_ritz_value(n_local, problem.symmetric, apply_a, nullptr, nullptr, &communicator,
                              problem.size(), restarts);
  // B^-1 by MUMPS through Amesos.
  dealii::SolverControl control;
  dealii::TrilinosWrappers::SolverDirect mass_inverse(
      control, dealii::TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
  mass_inverse.initialize(matrices.B);
  const Operator mass = [&](const double* x, double* y) {
    load(x, in);
    matrices.B.vmult(out, in);
    store(out, y);
  };
  const Operator op = [&](const double* x, double* y) {
    load(x, in);
    matrices.A.vmult(temporary, in);
    mass_inverse.solve(out, temporary);
    store(out, y);
  };
  return largest_ritz_value(n_local, true, op, &mass, &apply_a, &communicator, problem.size(),
                            restarts);
}

/// 0, 1, ..., n - 1: every row of a serial problem, for the row loops below.
std::vector<unsigned int> all_rows(const MatrixPair& problem)
{
  std::vector<unsigned int> rows(problem.size());
  std::iota(rows.begin(), rows.end(), 0u);
  return rows;
}

/// Gershgorin's bound of a whole or distributed matrix: the largest row sum of |a_ij|, and for
/// B the smallest a_ii - sum_j |a_ij|.
template <typename Matrix, typename Rows>
std::pair<double, double> row_bounds(const Matrix& matrix, const Rows& rows)
{
  double largest = 0.0, smallest_margin = std::numeric_limits<double>::max();
  for (const auto i : rows)
  {
    double diagonal = 0.0, sum = 0.0;
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
    {
      sum += std::abs(entry->value());
      if (entry->column() == i)
        diagonal = entry->value();
    }
    largest = std::max(largest, sum);
    smallest_margin = std::min(smallest_margin, 2 * diagonal - sum);
  }
  return {largest, smallest_margin};
}

/// An upper bound of every |lambda| and where it comes from.
struct UpperBound
{
  double value;
  const char* source;
};

UpperBound upper_bound_of(const MatrixPair& problem)
{
  double a_norm = 0.0, b_lower = 1.0;
  if (problem.distributed)
  {
    const auto a = row_bounds(problem.distributed->A, problem.distributed->owned);
    a_norm = dealii::Utilities::MPI::max(a.first, MPI_COMM_WORLD);
    if (!problem.distributed->identity_mass)
      b_lower = dealii::Utilities::MPI::min(
          row_bounds(problem.distributed->B, problem.distributed->owned).second, MPI_COMM_WORLD);
  }
  else
  {
    const std::vector<unsigned int> rows = all_rows(problem);
    a_norm = row_bounds(problem.A, rows).first;
    if (!problem.has_identity_mass())
      b_lower = row_bounds(problem.B, rows).second;
  }
  const double gershgorin =
      b_lower > 0.0 ? a_norm / b_lower : std::numeric_limits<double>::infinity();
  if (!std::isnan(problem.eigenvalue_bound) && problem.eigenvalue_bound < gershgorin)
    return {problem.eigenvalue_bound, "the largest element eigenvalue (Irons and Treharne)"};
  return {gershgorin, "Gershgorin's bound"};
}

/// max_i a_ii / b_ii, the largest Rayleigh quotient of a unit vector: a lower bound of the
/// largest eigenvalue of a symmetric pair with B positive definite, free of any iteration.
template <typename Matrix, typename Rows>
double diagonal_quotient(const Matrix& a, const Matrix* b, const Rows& rows)
{
  double largest = -std::numeric_limits<double>::infinity();
  for (const auto i : rows)
    largest = std::max(largest, a.diag_element(i) / (b ? b->diag_element(i) : 1.0));
  return largest;
}

double diagonal_lower_bound(const MatrixPair& problem)
{
  if (problem.distributed)
    return dealii::Utilities::MPI::max(
        diagonal_quotient(problem.distributed->A,
                          problem.distributed->identity_mass ? nullptr : &problem.distributed->B,
                          problem.distributed->owned),
        MPI_COMM_WORLD);
  const std::vector<unsigned int> rows = all_rows(problem);
  return diagonal_quotient(problem.A, problem.has_identity_mass() ? nullptr : &problem.B, rows);
}
} // namespace

double eigenvalue_upper_bound(const MatrixPair& problem)
{
  return upper_bound_of(problem).value;
}

namespace
{
/// The largest of the eigenvalues nearest a shift just above an upper bound: fast when the
/// bound is nearly attained, as the largest element eigenvalue is on a uniform mesh, where the
/// top of the spectrum is a cluster that a Lanczos iteration separates only slowly. Empty if
/// ARPACK does not converge within a few restarts.
std::optional<RitzValue> above_the_bound(const MatrixPair& problem, const double bound)
{
  try
  {
    ArpackOptions options;
    options.tolerance = 1e-10;
    options.maximum_backward_error = 1e-8;
    options.maximum_restarts = 15;
    options.arnoldi_vectors = 20;
    // The largest eigenvalue is wanted, not all copies of it.
    options.resolve_multiplicities = false;
    const Eigenpairs top = arpack_eigenpairs(problem, 2, (1.0 + 1e-9) * bound, options);
    const std::complex<double> value = top.values.back();
    // The residual of the pair, whose size bounds the distance to an eigenvalue.
    dealii::Vector<double> x(problem.size()), ax(problem.size()), bx(problem.size());
    for (unsigned int i = 0; i < x.size(); ++i)
      x[i] = top.vectors.back()[i].real();
    if (problem.distributed)
      return RitzValue{value, std::numeric_limits<double>::infinity()};
    problem.A.vmult(ax, x);
    if (problem.has_identity_mass())
      bx = x;
    else
      problem.B.vmult(bx, x);
    ax.add(-value.real(), bx);
    // ||r||_{B^-1} / ||x||_B <= ||r||_2 / (sqrt(lambda_min(B)) ||x||_B), lambda_min(B) from
    // Gershgorin.
    const std::vector<unsigned int> rows = all_rows(problem);
    const double b_lower = problem.has_identity_mass() ? 1.0 : row_bounds(problem.B, rows).second;
    const double estimate = b_lower > 0.0 ? ax.l2_norm() / std::sqrt(b_lower * (x * bx))
                                          : std::numeric_limits<double>::infinity();
    return RitzValue{value, estimate};
  }
  catch (const dealii::ExceptionBase&)
  {
    return std::nullopt;
  }
}

bool needs_solves(const MatrixPair& problem)
{
  return !problem.has_identity_mass() && (problem.distributed || !is_diagonal(problem.B));
}
} // namespace

HighestEigenvalue highest_eigenvalue(const MatrixPair& problem, const HighestEigenvalueMethod how)
{
  HighestEigenvalue result;
  const UpperBound bound = upper_bound_of(problem);
  result.upper_bound = bound.value;
  const auto error_of = [&](const RitzValue& ritz) {
    // A Ritz value of a symmetric pair lies below the largest eigenvalue, and that below the
    // upper bound.
    return problem.symmetric
               ? std::min(ritz.estimate, std::max(0.0, result.upper_bound - ritz.value.real()))
               : ritz.estimate;
  };
  const auto take = [&](const RitzValue& ritz, const char* method) {
    const double error = error_of(ritz);
    if (result.value == std::complex<double>() || error < result.error_bound)
    {
      result.value = ritz.value;
      result.error_bound = error;
      result.method = method;
    }
    result.converged =
        result.error_bound <= HighestEigenvalue::relative_tolerance * std::abs(result.value);
    return result.converged;
  };
  const auto regular = [&](const int restarts) {
    return problem.distributed ? distributed_highest(problem, restarts)
                               : serial_highest(problem, restarts);
  };
  const bool bound_known = problem.symmetric && std::isfinite(result.upper_bound);
  const char* const lanczos = problem.symmetric ? "ARPACK's Lanczos iteration, regular mode"
                                                : "ARPACK's Arnoldi iteration, regular mode";
  const char* const above = "ARPACK, shift-invert just above the upper bound";

  const bool iterate = how == HighestEigenvalueMethod::iteration ||
                       (how == HighestEigenvalueMethod::automatic &&
                        problem.size() <= HighestEigenvalue::automatic_iteration_size);
  if (!iterate && std::isfinite(result.upper_bound))
  {
    // Where no solve with B is needed, three restarts of Lanczos (24 vectors) or one of
    // Arnoldi (60, each dearer: a cluster at the top of a non-symmetric spectrum needs them)
    // pin down a top that is not clustered, for a small share of the lowest modes' time.
    if (how == HighestEigenvalueMethod::automatic && !needs_solves(problem) &&
        take(regular(problem.symmetric ? 3 : 1), lanczos))
      return result;
    // The bound, and how far below it the largest eigenvalue may lie: above the largest Ritz
    // value and the diagonal's quotients for a symmetric pair, above 0 otherwise.
    double lower = 0.0;
    if (problem.symmetric)
      lower = std::max(diagonal_lower_bound(problem), result.value.real());
    result.value = result.upper_bound;
    result.error_bound = result.upper_bound - lower;
    result.converged =
        result.error_bound <= HighestEigenvalue::relative_tolerance * result.upper_bound;
    result.is_upper_bound = true;
    result.method = std::string("the upper bound, ") + bound.source;
    return result;
  }

  // The budget: a few thousand operator applications at most, since dt_crit is a secondary
  // quantity; what is not pinned down by then is reported with its bound. The shift-invert
  // attempt needs an LU of an indefinite matrix, affordable on small or banded problems (a
  // bar's) only: UMFPACK's fill on a 3D Q2 mesh of 2e5 DoFs takes minutes.
  const unsigned int n = problem.size();
  const unsigned int width = problem.distributed ? n : bandwidth(problem.A);
  const bool banded = problem.distributed == nullptr && (n <= 20000 || width <= 64);
  const bool affordable_lu =
      banded || (problem.distributed == nullptr && n <= 300000 && double(width) * width <= 8.0 * n);
  if (needs_solves(problem) && bound_known)
  {
    // Every Lanczos step needs a solve with B: the shift-invert attempt (one factorisation)
    // comes first where the matrix is banded (a bar's), the bound then being nearly attained
    // at the scale of the spacing at the top.
    if (banded)
      if (const auto ritz = above_the_bound(problem, result.upper_bound);
          ritz && take(*ritz, above))
        return result;
    take(regular(20), lanczos);
    return result;
  }
  if (take(regular(30), lanczos))
    return result;
  // Shift-invert just above the bound where that is nearly attained.
  if (bound_known && affordable_lu &&
      result.upper_bound - result.value.real() <= 1e-3 * result.upper_bound)
    if (const auto ritz = above_the_bound(problem, result.upper_bound); ritz && take(*ritz, above))
      return result;
  take(regular(300), lanczos);
  return result;
}
} // namespace sphfem

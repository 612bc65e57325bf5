#pragma once

#include <complex>
#include <string>

namespace sphfem
{
struct MatrixPair;

/// How the highest eigenvalue is found.
enum class HighestEigenvalueMethod
{
  /// ARPACK until it is pinned down to HighestEigenvalue::relative_tolerance, within a budget
  /// of a few thousand operator applications and a shift-invert attempt.
  iteration,
  /// The upper bound alone, with the free lower estimate of the diagonal.
  bound,
  /// The iteration up to `automatic_iteration_size` unknowns; above, a short iteration where no
  /// solves are needed (a few restarts), and the bound where that does not pin it down.
  automatic
};

/// The eigenvalue of largest magnitude of A x = lambda B x, for the stable time step of
/// explicit central differences, dt_crit = 2 / omega_max.
struct HighestEigenvalue
{
  /// The estimate: ARPACK's Ritz value (for a symmetric pair a lower bound of the largest
  /// eigenvalue), or the upper bound where `is_upper_bound`.
  std::complex<double> value;
  /// Some eigenvalue lies within this distance of `value`: ||A x - value B x||_{B^-1} / ||x||_B
  /// for a symmetric pair (Kahan, Parlett), the relative residual ||A x - value x|| / ||x||
  /// otherwise (exact for normal matrices only).
  double error_bound = 0.0;
  /// An upper bound of every |lambda| from the matrices alone: the largest element eigenvalue
  /// where the method gives one (Irons and Treharne), or Gershgorin's.
  double upper_bound = 0.0;
  /// Whether error_bound is within `relative_tolerance` of |value|.
  bool converged = false;
  /// How `value` was found, for the summary.
  std::string method;
  /// Whether `value` is `upper_bound`: dt_crit from it is then a stable step, below the
  /// critical one by at most the error bound's share.
  bool is_upper_bound = false;

  /// What a run asks of it: 1e-7 relative.
  static constexpr double relative_tolerance = 1e-7;
  /// The largest problem whose highest eigenvalue `automatic` iterates for: above it the
  /// iteration costs more than the lowest modes it accompanies (a 2D FE_Q(1) square of 4e4
  /// DoFs: 2.1 s against 1.1 s).
  static constexpr unsigned int automatic_iteration_size = 10000;
};

/// By ARPACK's implicitly restarted Lanczos (symmetric) or Arnoldi method in regular mode, the
/// method made for extreme eigenvalues: no shift-invert far from the top of a clustered
/// spectrum. A symmetric pair with a diagonal B is solved as the standard problem
/// B^-1/2 A B^-1/2 y = lambda y; another B is factorised once (ARPACK's mode 2, B^-1 A in the
/// B inner product). Matrices distributed over MPI ranks go to PARPACK the same way, B^-1 by
/// Amesos. Never throws for lack of convergence: `converged` says whether the estimate is
/// pinned down, and `upper_bound` is there either way.
HighestEigenvalue
highest_eigenvalue(const MatrixPair& problem,
                   HighestEigenvalueMethod how = HighestEigenvalueMethod::iteration);

/// Gershgorin's upper bound of |lambda|: ||A||_inf for B = identity, ||A||_inf over
/// Gershgorin's lower bound of the smallest eigenvalue of B when that is positive; otherwise,
/// or if smaller, the method's own bound (MatrixPair::eigenvalue_bound). Infinity if none is
/// known.
double eigenvalue_upper_bound(const MatrixPair& problem);
} // namespace sphfem

#pragma once

#include <sphfem/solvers/dense_eigensolver.h>

#include <complex>
#include <mutex>

namespace sphfem
{
struct MatrixPair;

/// A pair whose normwise backward error ||A x - lambda B x|| / ((||A|| + |lambda| ||B||) ||x||)
/// exceeds this is refused: ARPACK through deal.II checks its own error codes only in debug
/// builds, so every pair is checked here.
constexpr double maximum_arpack_backward_error = 1e-10;

/// Where arpack_eigenpairs spent its wall time, in seconds: the factorisation of A - shift B,
/// the first run, the probes for missed copies of repeated eigenvalues and the deflated reruns
/// that collect them.
struct ArpackTimes
{
  double factorisation = 0.0;
  double first_run = 0.0;
  double probes = 0.0;
  double reruns = 0.0;
};

/// How arpack_eigenpairs() works.
struct ArpackOptions
{
  /// ARPACK's relative tolerance on the Ritz values of (A - shift B)^-1 B.
  double tolerance = 1e-12;
  /// A pair with a larger backward error is refused (ARPACK did not converge).
  double maximum_backward_error = maximum_arpack_backward_error;
  /// ARPACK's restarts; 0: max(1000, 10 n).
  unsigned int maximum_restarts = 0;
  /// Arnoldi vectors; 0: max(2 n + 2, n + 40).
  unsigned int arnoldi_vectors = 0;
  /// For a symmetric problem, rerun deflated by the eigenvectors found until no repeated
  /// eigenvalue is missed.
  bool resolve_multiplicities = true;
  /// If given, receives the wall times of the phases.
  ArpackTimes* times = nullptr;
};

/// The probe for missed copies of a repeated eigenvalue (resolve_multiplicities): a short run
/// of the deflated operator for one Ritz value, enough from a scrambled start.
struct ArpackProbe
{
  unsigned int vectors = 12;
  unsigned int restarts = 20;
  double tolerance = 1e-5;
};
constexpr ArpackProbe arpack_probe;

/// Component i of the start vector of a run: smooth, 1 + 0.1 sin(1.3 i), for the first;
/// pseudo-random in [-1, 1) (`scrambled`) for the probe and the deflated runs.
double arpack_start_component(unsigned int i, bool scrambled);

/// ARPACK keeps its state between calls in Fortran SAVE variables: whatever drives its serial
/// reverse communication holds this mutex for the whole iteration, one iteration at a time in a
/// process, whichever thread asks (PARPACK runs on ranks, never on threads side by side).
std::mutex& arpack_iteration_mutex();

/// The `n` eigenpairs of A x = lambda B x nearest `shift`, by ARPACK in shift-invert mode
/// (deal.II's ArpackSolver, Lanczos for symmetric problems, Arnoldi otherwise; PArpackSolver
/// under MPI) with A - shift B factorised once (ShiftedInverse; Amesos' MUMPS under MPI); sorted
/// by increasing real part, eigenvectors included. A Lanczos iteration from one start vector
/// resolves a repeated eigenvalue only through round-off and may return fewer copies than its
/// multiplicity (the cube's six-fold ones): for a symmetric problem the run is repeated with the
/// eigenvectors found projected out of the operator (B-orthogonally), until it finds none nearer
/// the shift than those it has. Throws when a pair's backward error exceeds the maximum.
Eigenpairs arpack_eigenpairs(const MatrixPair& problem,
                             unsigned int n,
                             double shift,
                             const ArpackOptions& options = {});

} // namespace sphfem

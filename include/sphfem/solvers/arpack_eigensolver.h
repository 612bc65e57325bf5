#pragma once

#include <sphfem/solvers/dense_eigensolver.h>

#include <complex>

namespace sphfem
{
struct MatrixPair;

/// A pair whose normwise backward error ||A x - lambda B x|| / ((||A|| + |lambda| ||B||) ||x||)
/// exceeds this is refused: ARPACK through deal.II checks its own error codes only in debug
/// builds, so every pair is checked here.
constexpr double maximum_arpack_backward_error = 1e-10;

/// The `n` eigenpairs of A x = lambda B x nearest `shift`, by ARPACK in shift-invert mode
/// (deal.II's ArpackSolver, Lanczos for symmetric problems, Arnoldi otherwise) with A - shift B
/// factorised by UMFPACK; sorted by increasing real part, eigenvectors included. `tolerance`
/// is ARPACK's relative tolerance on the Ritz values of (A - shift B)^-1 B. Throws when a pair's
/// backward error exceeds `maximum_backward_error` (ARPACK did not converge), ARPACK being
/// allowed `maximum_restarts` restarts (0: max(1000, 10 n)).
Eigenpairs arpack_eigenpairs(const MatrixPair& problem,
                             unsigned int n,
                             double shift,
                             double tolerance = 1e-12,
                             double maximum_backward_error = maximum_arpack_backward_error,
                             unsigned int maximum_restarts = 0);

} // namespace sphfem

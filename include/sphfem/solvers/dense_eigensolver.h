#pragma once

#include <complex>
#include <vector>

namespace sphfem
{
struct MatrixPair;

/// Eigenvalues of A x = lambda B x sorted by increasing real part and, if asked for, the
/// eigenvectors in the same order (column k belongs to values[k]).
struct Eigenpairs
{
  std::vector<std::complex<double>> values;
  /// vectors[k][i]: component i of eigenvector k; empty unless requested.
  std::vector<std::vector<std::complex<double>>> vectors;
};

/// Every eigenpair from LAPACK through deal.II's wrappers: for a symmetric problem xSYEVR after
/// diagonal scaling when B is diagonal (lumped mass), xSYGV otherwise; xGEEV (complex
/// eigenvalues kept) for a non-symmetric one. A LAPACK failure is an error, not a warning.
Eigenpairs compute_eigenpairs(const MatrixPair& problem, bool with_vectors);

/// What compute_eigenpairs costs for n unknowns: the bytes of its dense copies and of the
/// eigenvectors it returns, and LAPACK's operation count (Golub and Van Loan's estimates:
/// 10 n^3 for the nonsymmetric QR, 25 n^3 with the vectors; 4 n^3 and 9 n^3 symmetric).
struct DenseCost
{
  double bytes;
  double flops;
};
DenseCost dense_cost(unsigned int n, bool symmetric, bool with_vectors);

/// The eigenvalues alone.
std::vector<std::complex<double>> compute_all_eigenvalues(const MatrixPair& problem);
} // namespace sphfem

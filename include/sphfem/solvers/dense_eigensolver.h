#pragma once

#include <complex>
#include <vector>

namespace sphfem
{
struct DiscreteProblem;

/// Every eigenvalue of A x = lambda B x, sorted by increasing real part, from LAPACK through
/// deal.II's LAPACKFullMatrix: the symmetric generalised solver (xSYGV) when the problem is
/// symmetric, the general one (xGEEV, complex eigenvalues kept) otherwise.
std::vector<std::complex<double>> compute_all_eigenvalues(const DiscreteProblem& problem);
} // namespace sphfem

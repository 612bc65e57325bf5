#include <sphfem/core/discrete_problem.h>
#include <sphfem/solvers/dense_eigensolver.h>

#include <deal.II/lac/lapack_full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
std::vector<std::complex<double>> compute_all_eigenvalues(const DiscreteProblem& problem)
{
  const unsigned int n = problem.size();
  std::vector<std::complex<double>> eigenvalues(n);
  if (n == 0)
    return eigenvalues;

  dealii::LAPACKFullMatrix<double> a(n, n);
  a = problem.A;
  if (problem.symmetric)
  {
    dealii::LAPACKFullMatrix<double> b(n, n);
    if (problem.has_identity_mass())
      for (unsigned int i = 0; i < n; ++i)
        b(i, i) = 1.0;
    else
      b = problem.B;
    std::vector<dealii::Vector<double>> no_eigenvectors;
    a.compute_generalized_eigenvalues_symmetric(b, no_eigenvectors);
  }
  else
  {
    AssertThrow(problem.has_identity_mass(),
                dealii::ExcMessage("the general eigensolver takes B = identity only"));
    a.compute_eigenvalues();
  }
  for (unsigned int i = 0; i < n; ++i)
    eigenvalues[i] = a.eigenvalue(i);

  // deal.II reports a LAPACK failure only on the terminal; a failed solve leaves non-finite
  // values behind, which must not reach a spectrum.
  for (const auto& lambda : eigenvalues)
    AssertThrow(std::isfinite(lambda.real()) && std::isfinite(lambda.imag()),
                dealii::ExcMessage("LAPACK returned a non-finite eigenvalue: the eigensolver "
                                   "failed (is the mass matrix positive definite?)"));

  std::stable_sort(eigenvalues.begin(), eigenvalues.end(),
                   [](const auto& x, const auto& y) { return x.real() < y.real(); });
  return eigenvalues;
}
} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/solvers/matrix_tools.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/lapack_templates.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sphfem
{
namespace
{
using blas_int = dealii::types::blas_int;

void check(const blas_int info, const char* routine)
{
  AssertThrow(info == 0,
              dealii::ExcMessage(std::string("LAPACK ") + routine +
                                 " failed with info = " + std::to_string(info) +
                                 (info > 0 ? " (no convergence, or B not positive definite)"
                                           : " (an argument was invalid)")));
}

/// Whether B is diagonal (a lumped mass): then D^-1/2 A D^-1/2 y = lambda y is a standard
/// symmetric problem with x = D^-1/2 y, which xSYEVR (MRRR) solves faster than xSYGV.
bool has_diagonal_mass(const MatrixPair& problem)
{
  return problem.has_identity_mass() || is_diagonal(problem.B);
}

Eigenpairs scaled_symmetric_eigenpairs(const MatrixPair& problem, const bool with_vectors)
{
  const blas_int n = problem.size();
  std::vector<double> scale(n, 1.0);
  if (!problem.has_identity_mass())
    for (blas_int i = 0; i < n; ++i)
    {
      const double mass = problem.B.el(i, i);
      AssertThrow(mass > 0.0, dealii::ExcMessage("a lumped mass entry is not positive"));
      scale[i] = 1.0 / std::sqrt(mass);
    }
  std::vector<double> a(n * n, 0.0);
  for (blas_int i = 0; i < n; ++i)
    for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
      a[entry->column() * n + i] = scale[i] * entry->value() * scale[entry->column()];

  const char jobz = with_vectors ? 'V' : 'N', range = 'A', uplo = 'U';
  const double unused_bound = 0.0, abstol = 0.0;
  const blas_int unused_index = 0;
  blas_int found = 0, info = 0, lwork = -1, liwork = -1, optimal_iwork = 0;
  double optimal_work = 0.0;
  std::vector<double> w(n), z(with_vectors ? n * n : 1);
  std::vector<blas_int> support(2 * n);
  const blas_int ldz = with_vectors ? n : 1;
  dealii::syevr(&jobz, &range, &uplo, &n, a.data(), &n, &unused_bound, &unused_bound, &unused_index,
                &unused_index, &abstol, &found, w.data(), z.data(), &ldz, support.data(),
                &optimal_work, &lwork, &optimal_iwork, &liwork, &info);
  check(info, "dsyevr (workspace query)");
  lwork = static_cast<blas_int>(optimal_work);
  liwork = optimal_iwork;
  std::vector<double> work(lwork);
  std::vector<blas_int> iwork(liwork);
  dealii::syevr(&jobz, &range, &uplo, &n, a.data(), &n, &unused_bound, &unused_bound, &unused_index,
                &unused_index, &abstol, &found, w.data(), z.data(), &ldz, support.data(),
                work.data(), &lwork, iwork.data(), &liwork, &info);
  check(info, "dsyevr");
  AssertThrow(found == n, dealii::ExcMessage("dsyevr found " + std::to_string(found) + " of " +
                                             std::to_string(n) + " eigenvalues"));

  // xSYEVR returns the eigenvalues in ascending order.
  Eigenpairs pairs;
  pairs.values.assign(w.begin(), w.end());
  if (with_vectors)
    for (blas_int k = 0; k < n; ++k)
    {
      std::vector<std::complex<double>> x(n);
      for (blas_int i = 0; i < n; ++i)
        x[i] = scale[i] * z[k * n + i];
      pairs.vectors.push_back(std::move(x));
    }
  return pairs;
}

Eigenpairs symmetric_eigenpairs(const MatrixPair& problem, const bool with_vectors)
{
  if (has_diagonal_mass(problem))
    return scaled_symmetric_eigenpairs(problem, with_vectors);

  const blas_int n = problem.size();
  std::vector<double> a = dense_column_major(problem.A), b(n * n, 0.0);
  if (problem.has_identity_mass())
    for (blas_int i = 0; i < n; ++i)
      b[i * n + i] = 1.0;
  else
    b = dense_column_major(problem.B);

  const blas_int itype = 1;
  const char jobz = with_vectors ? 'V' : 'N', uplo = 'U';
  std::vector<double> w(n);
  blas_int lwork = -1, info = 0;
  double optimal_work = 0.0;
  dealii::sygv(&itype, &jobz, &uplo, &n, a.data(), &n, b.data(), &n, w.data(), &optimal_work,
               &lwork, &info);
  check(info, "dsygv (workspace query)");
  lwork = static_cast<blas_int>(optimal_work);
  std::vector<double> work(lwork);
  dealii::sygv(&itype, &jobz, &uplo, &n, a.data(), &n, b.data(), &n, w.data(), work.data(), &lwork,
               &info);
  check(info, "dsygv");

  // xSYGV returns the eigenvalues in ascending order.
  Eigenpairs pairs;
  pairs.values.assign(w.begin(), w.end());
  if (with_vectors)
    for (blas_int k = 0; k < n; ++k)
      pairs.vectors.emplace_back(a.begin() + k * n, a.begin() + (k + 1) * n);
  return pairs;
}

Eigenpairs general_eigenpairs(const MatrixPair& problem, const bool with_vectors)
{
  AssertThrow(problem.has_identity_mass(),
              dealii::ExcMessage("the general eigensolver takes B = identity only"));
  const blas_int n = problem.size();
  std::vector<double> a = dense_column_major(problem.A), wr(n), wi(n), vr(with_vectors ? n * n : 1);
  const char jobvl = 'N', jobvr = with_vectors ? 'V' : 'N';
  const blas_int one = 1, ldvr = with_vectors ? n : 1;
  blas_int lwork = -1, info = 0;
  double optimal_work = 0.0, unused = 0.0;
  dealii::geev(&jobvl, &jobvr, &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, vr.data(),
               &ldvr, &optimal_work, &lwork, &info);
  check(info, "dgeev (workspace query)");
  lwork = static_cast<blas_int>(optimal_work);
  std::vector<double> work(lwork);
  dealii::geev(&jobvl, &jobvr, &n, a.data(), &n, wr.data(), wi.data(), &unused, &one, vr.data(),
               &ldvr, work.data(), &lwork, &info);
  check(info, "dgeev");

  std::vector<std::complex<double>> values(n);
  for (blas_int k = 0; k < n; ++k)
    values[k] = {wr[k], wi[k]};
  std::vector<std::vector<std::complex<double>>> vectors;
  if (with_vectors)
    for (blas_int k = 0; k < n; ++k)
    {
      // A complex pair k, k+1 stores the real part in column k and the imaginary part in k+1.
      std::vector<std::complex<double>> v(n);
      const bool second_of_pair = k > 0 && wi[k] != 0.0 && wi[k] == -wi[k - 1];
      const blas_int real_column = second_of_pair ? k - 1 : k;
      for (blas_int i = 0; i < n; ++i)
      {
        const double re = vr[real_column * n + i];
        const double im =
            wi[k] == 0.0 ? 0.0 : (second_of_pair ? -1.0 : 1.0) * vr[(real_column + 1) * n + i];
        v[i] = {re, im};
      }
      vectors.push_back(std::move(v));
    }

  // Sort by increasing real part; a stable sort keeps each conjugate pair in LAPACK's order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return values[x].real() < values[y].real();
  });
  Eigenpairs pairs;
  for (const std::size_t k : order)
  {
    pairs.values.push_back(values[k]);
    if (with_vectors)
      pairs.vectors.push_back(std::move(vectors[k]));
  }
  return pairs;
}
} // namespace

Eigenpairs compute_eigenpairs(const MatrixPair& problem, const bool with_vectors)
{
  if (problem.size() == 0)
    return {};
  if (problem.distributed)
    return compute_eigenpairs(gathered(problem), with_vectors);
  Eigenpairs pairs = problem.symmetric ? symmetric_eigenpairs(problem, with_vectors)
                                       : general_eigenpairs(problem, with_vectors);
  for (const auto& lambda : pairs.values)
    AssertThrow(std::isfinite(lambda.real()) && std::isfinite(lambda.imag()),
                dealii::ExcMessage("LAPACK returned a non-finite eigenvalue"));
  return pairs;
}

DenseCost dense_cost(const unsigned int n, const bool symmetric, const bool with_vectors)
{
  const double n2 = double(n) * n;
  // A and B, and with the vectors LAPACK's real ones and the complex ones returned.
  const double bytes = (with_vectors ? 40.0 : 16.0) * n2;
  const double flops =
      (symmetric ? (with_vectors ? 9.0 : 4.0) : (with_vectors ? 25.0 : 10.0)) * n2 * n;
  return {bytes, flops};
}

std::vector<std::complex<double>> compute_all_eigenvalues(const MatrixPair& problem)
{
  return compute_eigenpairs(problem, false).values;
}
} // namespace sphfem

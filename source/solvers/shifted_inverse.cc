#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/solvers/blas_threads.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/shifted_inverse.h>

#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/vector.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/UmfPackSupport>

#include <algorithm>
#include <optional>
#include <vector>

namespace sphfem
{
namespace
{
using EigenMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// A banded matrix (a bar's) is factorised in O(n b^2) by either, and UMFPACK gives the
/// results sphfem has always given.
constexpr unsigned int widest_band_for_lu = 64;

/// A - shift B, or its lower triangle (which CHOLMOD reads), as an Eigen matrix.
EigenMatrix
shifted_eigen_matrix(const MatrixPair& problem, const double shift, const bool lower_triangle_only)
{
  const unsigned int n = problem.size();
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(problem.A.n_nonzero_elements() / (lower_triangle_only ? 2 : 1) + n);
  const auto kept = [&](const unsigned int i, const unsigned int j) {
    return !lower_triangle_only || j <= i;
  };
  for (unsigned int i = 0; i < n; ++i)
  {
    for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
      if (kept(i, entry->column()))
        entries.emplace_back(i, entry->column(), entry->value());
    if (problem.has_identity_mass())
      entries.emplace_back(i, i, -shift);
    else
      for (auto entry = problem.B.begin(i); entry != problem.B.end(i); ++entry)
        if (kept(i, entry->column()))
          entries.emplace_back(i, entry->column(), -shift * entry->value());
  }
  EigenMatrix matrix(n, n);
  matrix.setFromTriplets(entries.begin(), entries.end());
  return matrix;
}

/// A - shift B as a deal.II matrix, for UMFPACK.
void shifted_matrix(const MatrixPair& problem,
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
} // namespace

struct ShiftedInverse::Implementation
{
  std::optional<Eigen::CholmodSupernodalLLT<EigenMatrix, Eigen::Lower>> cholesky;
  std::optional<Eigen::UmfPackLU<EigenMatrix>> wide_lu;
  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> matrix;
  dealii::SparseDirectUMFPACK lu;
  bool one_blas_thread = true;
};

ShiftedInverse::ShiftedInverse(const MatrixPair& problem, const double shift)
  : implementation(std::make_unique<Implementation>())
{
  if (problem.symmetric && shift <= 0.0 && bandwidth(problem.A) > widest_band_for_lu)
  {
    auto& cholesky = implementation->cholesky.emplace();
    cholesky.compute(shifted_eigen_matrix(problem, shift, true));
    if (cholesky.info() == Eigen::Success)
    {
      const double entries = cholesky.cholmod().lnz;
      implementation->one_blas_thread = entries < wide_factor_entries_per_column * problem.size() ||
                                        entries < large_factor_entries;
      return;
    }
    implementation->cholesky.reset();
  }
  if (bandwidth(problem.A) > widest_band_for_lu)
  {
    // A 2D or 3D operator: a nested-dissection ordering (METIS) fills less, and one solve with
    // the factors is enough. UMFPACK's default iterative refinement (two more solves, each
    // with a residual) triples the cost of every ARPACK step, while its residual is
    // already near round-off (1e-12 measured for 2.5e5 particles) and every eigenpair's
    // backward error is checked against A itself afterwards.
    auto& lu = implementation->wide_lu.emplace();
    lu.umfpackControl()(UMFPACK_ORDERING) = UMFPACK_ORDERING_METIS;
    lu.umfpackControl()(UMFPACK_IRSTEP) = 0;
    lu.compute(shifted_eigen_matrix(problem, shift, false));
    AssertThrow(lu.info() == Eigen::Success,
                dealii::ExcMessage("UMFPACK could not factorise A - shift B: the shift is an "
                                   "eigenvalue, or A is singular"));
    return;
  }
  shifted_matrix(problem, shift, implementation->pattern, implementation->matrix);
  implementation->lu.initialize(implementation->matrix);
}

ShiftedInverse::~ShiftedInverse() = default;

void ShiftedInverse::vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const
{
  std::optional<BlasThreads> one_blas_thread;
  if (implementation->one_blas_thread)
    one_blas_thread.emplace(1);
  if (!implementation->cholesky && !implementation->wide_lu)
  {
    implementation->lu.vmult(dst, src);
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> in(src.begin(), src.size());
  Eigen::Map<Eigen::VectorXd> out(dst.begin(), dst.size());
  if (implementation->cholesky)
    out = implementation->cholesky->solve(in);
  else
    out = implementation->wide_lu->solve(in);
}

std::string ShiftedInverse::factorisation() const
{
  return implementation->cholesky ? "CHOLMOD" : "UMFPACK";
}

bool ShiftedInverse::solves_on_one_blas_thread() const
{
  return implementation->one_blas_thread;
}
} // namespace sphfem

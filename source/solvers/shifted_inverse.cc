#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/solvers/matrix_tools.h>
#include <sphfem/solvers/shifted_inverse.h>

#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/vector.h>

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>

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

/// The lower triangle of A - shift B, which CHOLMOD reads.
EigenMatrix lower_triangle(const MatrixPair& problem, const double shift)
{
  const unsigned int n = problem.size();
  std::vector<Eigen::Triplet<double, int>> entries;
  entries.reserve(problem.A.n_nonzero_elements() / 2 + n);
  for (unsigned int i = 0; i < n; ++i)
  {
    for (auto entry = problem.A.begin(i); entry != problem.A.end(i); ++entry)
      if (entry->column() <= i)
        entries.emplace_back(i, entry->column(), entry->value());
    if (problem.has_identity_mass())
      entries.emplace_back(i, i, -shift);
    else
      for (auto entry = problem.B.begin(i); entry != problem.B.end(i); ++entry)
        if (entry->column() <= i)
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
  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> matrix;
  dealii::SparseDirectUMFPACK lu;
};

ShiftedInverse::ShiftedInverse(const MatrixPair& problem, const double shift)
  : implementation(std::make_unique<Implementation>())
{
  if (problem.symmetric && shift <= 0.0 && bandwidth(problem.A) > widest_band_for_lu)
  {
    auto& cholesky = implementation->cholesky.emplace();
    cholesky.compute(lower_triangle(problem, shift));
    if (cholesky.info() == Eigen::Success)
      return;
    implementation->cholesky.reset();
  }
  shifted_matrix(problem, shift, implementation->pattern, implementation->matrix);
  implementation->lu.initialize(implementation->matrix);
}

ShiftedInverse::~ShiftedInverse() = default;

void ShiftedInverse::vmult(dealii::Vector<double>& dst, const dealii::Vector<double>& src) const
{
  if (!implementation->cholesky)
  {
    implementation->lu.vmult(dst, src);
    return;
  }
  const Eigen::Map<const Eigen::VectorXd> in(src.begin(), src.size());
  Eigen::Map<Eigen::VectorXd> out(dst.begin(), dst.size());
  out = implementation->cholesky->solve(in);
}

std::string ShiftedInverse::factorisation() const
{
  return implementation->cholesky ? "CHOLMOD" : "UMFPACK";
}
} // namespace sphfem

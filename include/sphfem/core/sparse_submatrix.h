#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <memory>
#include <vector>

namespace sphfem
{
/// The rows and columns `kept` (increasing) of `matrix`, renumbered 0, 1, ...: how a fixed
/// end is eliminated rather than penalised, so that no spurious eigenvalue appears.
/// `pattern` receives the sparsity pattern `result` refers to.
void extract_submatrix(const dealii::SparseMatrix<double>& matrix,
                       const std::vector<unsigned int>& kept,
                       dealii::SparsityPattern& pattern,
                       dealii::SparseMatrix<double>& result);
} // namespace sphfem

#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <utility>
#include <vector>

namespace sphfem
{
/// A sparse matrix written row by row as (column, value) pairs, then turned into a deal.II
/// SparsityPattern and SparseMatrix. Repeated entries add up.
class SparseRowBuilder
{
public:
  SparseRowBuilder(unsigned int n_rows, unsigned int n_columns);

  void add(unsigned int row, unsigned int column, double value);

  /// Room for `n` more entries in `row`, so that a row written at once grows only once.
  void reserve(unsigned int row, unsigned int n);

  /// `pattern` receives the sparsity pattern `matrix` refers to.
  void build(dealii::SparsityPattern& pattern, dealii::SparseMatrix<double>& matrix);

private:
  unsigned int n_columns;
  std::vector<std::vector<std::pair<unsigned int, double>>> rows;
};
} // namespace sphfem

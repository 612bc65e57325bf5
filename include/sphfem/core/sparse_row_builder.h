#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <utility>
#include <vector>

namespace sphfem
{
/// A matrix as rows of strictly increasing columns: row r's are column[start[r]] to
/// column[start[r + 1]], with their values.
struct SortedRows
{
  unsigned int n_columns = 0;
  std::vector<std::size_t> start{0};
  std::vector<unsigned int> column;
  std::vector<double> value;

  unsigned int n_rows() const { return start.size() - 1; }
  /// Ends the row that the columns and values added since the last one make.
  void end_row() { start.push_back(column.size()); }
};

/// `matrix` holding `rows`, on `pattern`, which this builds from their columns (a square
/// matrix keeps every diagonal, zero where its row has none).
void build_matrix(const SortedRows& rows,
                  dealii::SparsityPattern& pattern,
                  dealii::SparseMatrix<double>& matrix);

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

#pragma once

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <cstdint>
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

/// A matrix summed one row at a time in a dense array, each column marked by the row that
/// last wrote it: the entries of a column add up in the order they come, the first as added to
/// a zero; a row ends appended to SortedRows with its columns in increasing order.
class RowAccumulator
{
public:
  explicit RowAccumulator(const unsigned int n_columns)
    : sum(n_columns)
    , row_of(n_columns, 0)
    , columns(n_columns)
  {
  }

  void add(const unsigned int column, const double value)
  {
    if (row_of[column] != row)
    {
      row_of[column] = row;
      sum[column] = 0.0 + value;
      columns[n_in_row++] = column;
    }
    else
      sum[column] += value;
  }

  /// Appends the row summed since the last one to `rows` and starts the next.
  void end_row(SortedRows& rows);

private:
  std::vector<double> sum;
  /// 1 + the row that last wrote each column; the row being summed is `row`.
  std::vector<unsigned int> row_of;
  unsigned int row = 1;
  /// The row's columns, the first n_in_row of them, in the order they came.
  std::vector<unsigned int> columns;
  unsigned int n_in_row = 0;
  std::vector<std::uint64_t> marks;
};

/// The values of row `row` of a square deal.II matrix, contiguous: the diagonal first, then the
/// other columns in the order of the pattern's row.
inline double* square_row_values(dealii::SparseMatrix<double>& matrix, const unsigned int row)
{
  return &matrix.diag_element(row);
}

/// The same, to read: deal.II gives the address only through its non-const accessor, which
/// writes nothing.
inline const double* square_row_values(const dealii::SparseMatrix<double>& matrix,
                                       const unsigned int row)
{
  return &const_cast<dealii::SparseMatrix<double>&>(matrix).diag_element(row);
}

/// `matrix` holding `rows`, on `pattern`, which this builds from their columns (a square
/// matrix keeps every diagonal, zero where its row has none).
void build_matrix(const SortedRows& rows,
                  dealii::SparsityPattern& pattern,
                  dealii::SparseMatrix<double>& matrix);

/// The values of `rows` into `matrix`, whose pattern holds exactly their columns (and, square,
/// every diagonal), as build_matrix() or an earlier call with the same columns built it.
void copy_values(const SortedRows& rows, dealii::SparseMatrix<double>& matrix);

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

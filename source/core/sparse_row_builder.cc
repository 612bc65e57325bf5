#include <sphfem/core/sort_indices.h>
#include <sphfem/core/sparse_row_builder.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <algorithm>
#include <cstdint>

namespace sphfem
{
SparseRowBuilder::SparseRowBuilder(const unsigned int n_rows, const unsigned int n_columns)
  : n_columns(n_columns)
  , rows(n_rows)
{
}

void SparseRowBuilder::add(const unsigned int row, const unsigned int column, const double value)
{
  Assert(row < rows.size() && column < n_columns, dealii::ExcInternalError());
  rows[row].emplace_back(column, value);
}

void SparseRowBuilder::reserve(const unsigned int row, const unsigned int n)
{
  rows[row].reserve(rows[row].size() + n);
}

void SparseRowBuilder::build(dealii::SparsityPattern& pattern, dealii::SparseMatrix<double>& matrix)
{
  // Each row sorted by column, repeated columns summed. A row whose columns already increase
  // strictly is left as it is, which is what sorting it would give.
  const auto by_column = [](const auto& a, const auto& b) { return a.first < b.first; };
  const auto strictly_increasing = [](const std::vector<std::pair<unsigned int, double>>& row) {
    for (std::size_t k = 1; k < row.size(); ++k)
      if (row[k - 1].first >= row[k].first)
        return false;
    return true;
  };
  SortedRows sorted;
  sorted.n_columns = n_columns;
  for (auto& row : rows)
  {
    if (!strictly_increasing(row))
      std::sort(row.begin(), row.end(), by_column);
    for (std::size_t k = 0; k < row.size(); ++k)
      if (k > 0 && row[k - 1].first == row[k].first)
        sorted.value.back() += row[k].second;
      else
      {
        sorted.column.push_back(row[k].first);
        sorted.value.push_back(0.0 + row[k].second); // as added to a zero (-0 to +0)
      }
    sorted.end_row();
    std::vector<std::pair<unsigned int, double>>().swap(row);
  }
  build_matrix(sorted, pattern, matrix);
}

void RowAccumulator::end_row(SortedRows& rows)
{
  sort_distinct_indices(columns.data(), columns.data() + n_in_row, marks);
  rows.column.insert(rows.column.end(), columns.begin(), columns.begin() + n_in_row);
  const std::size_t first = rows.value.size();
  rows.value.resize(first + n_in_row);
  for (unsigned int k = 0; k < n_in_row; ++k)
    rows.value[first + k] = sum[columns[k]];
  rows.end_row();
  n_in_row = 0;
  ++row;
}

void build_matrix(const SortedRows& rows,
                  dealii::SparsityPattern& pattern,
                  dealii::SparseMatrix<double>& matrix)
{
  const unsigned int n = rows.n_rows();
  dealii::DynamicSparsityPattern sorted_rows(n, rows.n_columns);
  for (unsigned int r = 0; r < n; ++r)
    sorted_rows.add_entries(r, rows.column.begin() + rows.start[r],
                            rows.column.begin() + rows.start[r + 1], true);
  // deal.II copies a pattern of sorted rows without sorting and compacting them again.
  pattern.copy_from(sorted_rows);
  matrix.reinit(pattern);
  copy_values(rows, matrix);
}

void copy_values(const SortedRows& rows, dealii::SparseMatrix<double>& matrix)
{
  Assert(matrix.m() == rows.n_rows(), dealii::ExcDimensionMismatch(matrix.m(), rows.n_rows()));
  Assert(matrix.n() == rows.n_columns, dealii::ExcDimensionMismatch(matrix.n(), rows.n_columns));
  // A square matrix keeps its diagonal first in each row, then the other columns in increasing
  // order: the row's own, one for one.
  const unsigned int n = rows.n_rows();
  const bool square = n == rows.n_columns;
  const auto mismatch = [] {
    return dealii::ExcMessage("copy_values: the matrix's pattern is not that of the rows");
  };
  if (!square)
  {
    for (unsigned int r = 0; r < n; ++r)
    {
      std::size_t k = rows.start[r];
      for (auto entry = matrix.begin(r); entry != matrix.end(r); ++entry, ++k)
      {
        AssertThrow(k < rows.start[r + 1] && rows.column[k] == entry->column(), mismatch());
        entry->value() = rows.value[k];
      }
      AssertThrow(k == rows.start[r + 1], mismatch());
    }
    return;
  }
  const dealii::SparsityPattern& pattern = matrix.get_sparsity_pattern();
  for (unsigned int r = 0; r < n; ++r)
  {
    const auto first = rows.column.begin() + rows.start[r];
    const auto last = rows.column.begin() + rows.start[r + 1];
    const auto diagonal = std::lower_bound(first, last, r);
    const bool has_diagonal = diagonal != last && *diagonal == r;
    const unsigned int length = pattern.row_length(r);
    AssertThrow(length == (last - first) + (has_diagonal ? 0 : 1), mismatch());
    // The row's entries in order, but for the diagonal, which comes first.
    const std::size_t diagonal_entry = diagonal - rows.column.begin();
    double* const values = square_row_values(matrix, r);
    values[0] = has_diagonal ? rows.value[diagonal_entry] : 0.0;
    std::size_t k = rows.start[r];
    for (unsigned int j = 1; j < length; ++j, ++k)
    {
      if (has_diagonal && k == diagonal_entry)
        ++k;
      AssertThrow(rows.column[k] == pattern.column_number(r, j), mismatch());
      values[j] = rows.value[k];
    }
  }
}
} // namespace sphfem

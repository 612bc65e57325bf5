#include <sphfem/core/sparse_row_builder.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <algorithm>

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
  // Each row sorted by column, repeated columns summed in that order. A row whose columns
  // already increase strictly is left as it is, which is what sorting it would give.
  const auto by_column = [](const auto& a, const auto& b) { return a.first < b.first; };
  const auto strictly_increasing = [](const std::vector<std::pair<unsigned int, double>>& row) {
    for (std::size_t k = 1; k < row.size(); ++k)
      if (row[k - 1].first >= row[k].first)
        return false;
    return true;
  };
  dealii::DynamicSparsityPattern sorted_rows(rows.size(), n_columns);
  std::vector<unsigned int> columns;
  for (unsigned int r = 0; r < rows.size(); ++r)
  {
    auto& row = rows[r];
    if (!strictly_increasing(row))
      std::sort(row.begin(), row.end(), by_column);
    std::size_t kept = 0;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (kept > 0 && row[kept - 1].first == row[k].first)
        row[kept - 1].second += row[k].second;
      else
        row[kept++] = {row[k].first, 0.0 + row[k].second}; // as added to a zero (-0 to +0)
    row.resize(kept);
    columns.resize(kept);
    for (std::size_t k = 0; k < kept; ++k)
      columns[k] = row[k].first;
    sorted_rows.add_entries(r, columns.begin(), columns.end(), true);
  }
  // deal.II copies a pattern of sorted rows without sorting and compacting them again.
  pattern.copy_from(sorted_rows);
  matrix.reinit(pattern);
  // A square matrix keeps its diagonal first in each row, then the other columns in increasing
  // order; a diagonal no row gave stays zero.
  for (unsigned int r = 0; r < rows.size(); ++r)
  {
    auto value = rows[r].begin();
    for (auto entry = matrix.begin(r); entry != matrix.end(r); ++entry)
    {
      const unsigned int column = entry->column();
      if (pattern.n_rows() == pattern.n_cols() && column == r)
      {
        const auto diagonal =
            std::lower_bound(rows[r].begin(), rows[r].end(), std::make_pair(r, 0.0), by_column);
        if (diagonal != rows[r].end() && diagonal->first == r)
          entry->value() = diagonal->second;
        continue;
      }
      while (value->first != column)
        ++value;
      entry->value() = value->second;
    }
  }
}
} // namespace sphfem

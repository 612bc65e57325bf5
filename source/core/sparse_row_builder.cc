#include <sphfem/core/sparse_row_builder.h>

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
  // Each row sorted by column, repeated columns summed in that order.
  for (auto& row : rows)
  {
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t kept = 0;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (kept > 0 && row[kept - 1].first == row[k].first)
        row[kept - 1].second += row[k].second;
      else
        row[kept++] = {row[k].first, 0.0 + row[k].second}; // as added to a zero (-0 to +0)
    row.resize(kept);
  }
  // deal.II reads the columns and then the values from the rows of (column, value) pairs.
  pattern.copy_from(rows.size(), n_columns, rows.begin(), rows.end());
  matrix.reinit(pattern);
  matrix.copy_from(rows.begin(), rows.end());
}
} // namespace sphfem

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
  // Each row sorted by column, repeated columns summed in that order.
  std::vector<std::vector<unsigned int>> columns(rows.size());
  for (unsigned int i = 0; i < rows.size(); ++i)
  {
    auto& row = rows[i];
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t kept = 0;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (kept > 0 && row[kept - 1].first == row[k].first)
        row[kept - 1].second += row[k].second;
      else
        row[kept++] = {row[k].first, 0.0 + row[k].second}; // as added to a zero (-0 to +0)
    row.resize(kept);
    columns[i].reserve(kept);
    for (const auto& entry : row)
      columns[i].push_back(entry.first);
  }
  // deal.II stores the diagonal of a square matrix first, present or not: the values are
  // written along each row of the pattern, every entry of it once.
  pattern.copy_from(rows.size(), n_columns, columns.begin(), columns.end());
  matrix.reinit(pattern);
  for (unsigned int i = 0; i < rows.size(); ++i)
  {
    const auto& row = rows[i];
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
    {
      const auto found =
          std::lower_bound(row.begin(), row.end(), entry->column(),
                           [](const auto& pair, const unsigned int c) { return pair.first < c; });
      if (found != row.end() && found->first == entry->column())
        entry->value() = found->second;
    }
  }
}
} // namespace sphfem

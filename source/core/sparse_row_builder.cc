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

void SparseRowBuilder::build(dealii::SparsityPattern& pattern, dealii::SparseMatrix<double>& matrix)
{
  for (auto& row : rows)
    std::sort(row.begin(), row.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });

  dealii::DynamicSparsityPattern dsp(rows.size(), n_columns);
  for (unsigned int i = 0; i < rows.size(); ++i)
    for (const auto& [column, value] : rows[i])
      dsp.add(i, column);
  pattern.copy_from(dsp);

  matrix.reinit(pattern);
  for (unsigned int i = 0; i < rows.size(); ++i)
    for (const auto& [column, value] : rows[i])
      matrix.add(i, column, value);
}
} // namespace sphfem

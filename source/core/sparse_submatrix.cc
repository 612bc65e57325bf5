#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/core/sparse_submatrix.h>

#include <deal.II/base/exceptions.h>

namespace sphfem
{
void extract_submatrix(const dealii::SparseMatrix<double>& matrix,
                       const std::vector<unsigned int>& kept,
                       dealii::SparsityPattern& pattern,
                       dealii::SparseMatrix<double>& result)
{
  constexpr unsigned int dropped = dealii::numbers::invalid_unsigned_int;
  std::vector<unsigned int> new_index(matrix.m(), dropped);
  for (unsigned int i = 0; i < kept.size(); ++i)
  {
    Assert(kept[i] < matrix.m() && (i == 0 || kept[i - 1] < kept[i]),
           dealii::ExcMessage("kept indices must be increasing and inside the matrix"));
    new_index[kept[i]] = i;
  }

  SparseRowBuilder builder(kept.size(), kept.size());
  for (unsigned int i = 0; i < kept.size(); ++i)
    for (auto entry = matrix.begin(kept[i]); entry != matrix.end(kept[i]); ++entry)
      if (new_index[entry->column()] != dropped)
        builder.add(i, new_index[entry->column()], entry->value());
  builder.build(pattern, result);
}
} // namespace sphfem

#include <sphfem/solvers/matrix_tools.h>

#include <deal.II/lac/sparse_matrix.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
std::vector<double> dense_column_major(const dealii::SparseMatrix<double>& matrix)
{
  const std::size_t n = matrix.m();
  std::vector<double> values(n * matrix.n(), 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      values[entry->column() * n + i] = entry->value();
  return values;
}

double infinity_norm(const dealii::SparseMatrix<double>& matrix)
{
  if (matrix.empty())
    return 1.0;
  double norm = 0.0;
  for (unsigned int i = 0; i < matrix.m(); ++i)
  {
    double row = 0.0;
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      row += std::abs(entry->value());
    norm = std::max(norm, row);
  }
  return norm;
}

unsigned int bandwidth(const dealii::SparseMatrix<double>& matrix)
{
  unsigned int width = 0;
  for (unsigned int i = 0; i < matrix.m(); ++i)
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      width = std::max<unsigned int>(width, i > entry->column() ? i - entry->column()
                                                                : entry->column() - i);
  return width;
}
bool is_diagonal(const dealii::SparseMatrix<double>& matrix)
{
  for (unsigned int i = 0; i < matrix.m(); ++i)
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      if (entry->column() != i && entry->value() != 0.0)
        return false;
  return true;
}
} // namespace sphfem

#include <sphfem/core/sort_indices.h>
#include <sphfem/core/sparse_row_builder.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>
#include <utility>

using namespace sphfem;

namespace
{
/// Entries added out of order with repeated columns, in rows with and without their diagonal:
/// the matrix holds their sums (small integers, so that any order of summation is exact), the
/// pattern exactly the columns given plus, in a square matrix, every diagonal (zero where no
/// row gave it).
void check_rows(const unsigned int n_rows, const unsigned int n_columns)
{
  std::mt19937 random(7);
  // The last row is written in increasing order alone, below.
  std::uniform_int_distribution<unsigned int> row_of(0, n_rows - 2);
  std::uniform_int_distribution<unsigned int> column_of(0, n_columns - 1);
  std::uniform_int_distribution<int> value_of(-4, 4);
  SparseRowBuilder builder(n_rows, n_columns);
  std::map<std::pair<unsigned int, unsigned int>, double> expected;
  for (unsigned int k = 0; k < 400; ++k)
  {
    const unsigned int row = row_of(random);
    // Row 3 is kept without its diagonal.
    unsigned int column = column_of(random);
    if (row == 3 && column == 3)
      column = (column + 1) % n_columns;
    const double value = value_of(random);
    builder.add(row, column, value);
    expected[{row, column}] += value;
  }
  // A row whose columns already increase, diagonal included.
  for (unsigned int column = 0; column < n_columns; column += 3)
  {
    builder.add(n_rows - 1, column, 1.0 + column);
    expected[{n_rows - 1, column}] += 1.0 + column;
  }
  dealii::SparsityPattern pattern;
  dealii::SparseMatrix<double> matrix;
  builder.build(pattern, matrix);

  const bool square = n_rows == n_columns;
  std::size_t n_diagonals_added = 0;
  if (square)
    for (unsigned int i = 0; i < n_rows; ++i)
      n_diagonals_added += expected.count({i, i}) == 0;
  EXPECT_EQ(pattern.n_nonzero_elements(), expected.size() + n_diagonals_added);
  for (const auto& [entry, value] : expected)
  {
    ASSERT_TRUE(pattern.exists(entry.first, entry.second));
    EXPECT_EQ(matrix.el(entry.first, entry.second), value)
        << "(" << entry.first << ", " << entry.second << ")";
  }
  for (unsigned int i = 0; i < n_rows; ++i)
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
    {
      if (expected.count({i, entry->column()}))
        continue;
      EXPECT_TRUE(square && entry->column() == i);
      EXPECT_EQ(entry->value(), 0.0);
    }
  EXPECT_TRUE(!square || expected.count({3u, 3u}) == 0);

  // New values on the same columns go in place (a diagonal no row gives stays zero); rows with
  // an entry fewer are refused.
  SortedRows doubled;
  doubled.n_columns = n_columns;
  for (unsigned int i = 0; i < n_rows; ++i)
  {
    for (auto entry = expected.lower_bound({i, 0});
         entry != expected.end() && entry->first.first == i; ++entry)
    {
      doubled.column.push_back(entry->first.second);
      doubled.value.push_back(2.0 * entry->second);
    }
    doubled.end_row();
  }
  copy_values(doubled, matrix);
  for (const auto& [entry, value] : expected)
    EXPECT_EQ(matrix.el(entry.first, entry.second), 2.0 * value)
        << "(" << entry.first << ", " << entry.second << ")";
  if (square)
  {
    EXPECT_EQ(matrix.el(3, 3), 0.0);
  }
  // Not the diagonal, which a square pattern keeps whether a row gives it or not.
  SortedRows shorter = doubled;
  std::size_t dropped = shorter.start[1];
  if (shorter.column[dropped] == 1)
    ++dropped;
  ASSERT_LT(dropped, shorter.start[2]);
  shorter.column.erase(shorter.column.begin() + dropped);
  shorter.value.erase(shorter.value.begin() + dropped);
  for (std::size_t r = 2; r < shorter.start.size(); ++r)
    --shorter.start[r];
  EXPECT_THROW(copy_values(shorter, matrix), dealii::ExceptionBase);
}
} // namespace

TEST(SparseRowBuilder, SquareRowsSumTheirEntriesAndKeepEveryDiagonal)
{
  check_rows(30, 30);
}

TEST(SparseRowBuilder, RectangularRowsSumTheirEntries)
{
  check_rows(30, 17);
  check_rows(12, 41);
}

// A row accumulated out of order, with repeated columns, in a narrow range (ordered by its
// bit set) and in a wide one (sorted): increasing columns, each holding its sum.
TEST(RowAccumulator, GivesEachRowsColumnsInOrderWithTheirSums)
{
  const unsigned int n_columns = 5000;
  RowAccumulator accumulator(n_columns);
  SortedRows rows;
  rows.n_columns = n_columns;
  std::mt19937 random(11);
  std::vector<std::map<unsigned int, double>> expected;
  for (const unsigned int range : {40u, 4999u, 200u})
  {
    std::uniform_int_distribution<unsigned int> column_of(n_columns - 1 - range, n_columns - 1);
    std::uniform_int_distribution<int> value_of(-4, 4);
    expected.emplace_back();
    for (unsigned int k = 0; k < 60; ++k)
    {
      const unsigned int column = column_of(random);
      const double value = value_of(random);
      accumulator.add(column, value);
      expected.back()[column] += value;
    }
    accumulator.end_row(rows);
  }
  ASSERT_EQ(rows.n_rows(), 3u);
  for (unsigned int r = 0; r < 3; ++r)
  {
    ASSERT_EQ(rows.start[r + 1] - rows.start[r], expected[r].size()) << "row " << r;
    std::size_t k = rows.start[r];
    for (const auto& [column, value] : expected[r])
    {
      EXPECT_EQ(rows.column[k], column) << "row " << r;
      EXPECT_EQ(rows.value[k], value) << "row " << r << " column " << column;
      ++k;
    }
  }
}

// Distinct indices in a narrow range (read from a bit set) and in a wide one (sorted), and the
// trivial lengths: the order std::sort gives.
TEST(SortDistinctIndices, GivesTheOrderOfASort)
{
  std::mt19937 random(5);
  std::vector<std::uint64_t> marks;
  for (const unsigned int range : {0u, 1u, 70u, 700u, 100000u})
    for (const unsigned int n : {0u, 1u, 2u, 50u})
    {
      if (n > range + 1)
        continue;
      std::vector<unsigned int> all(range + 1);
      std::iota(all.begin(), all.end(), 1000u);
      std::shuffle(all.begin(), all.end(), random);
      std::vector<unsigned int> indices(all.begin(), all.begin() + n);
      std::vector<unsigned int> expected = indices;
      std::sort(expected.begin(), expected.end());
      sort_distinct_indices(indices.data(), indices.data() + indices.size(), marks);
      EXPECT_EQ(indices, expected) << n << " indices in a range of " << range + 1;
    }
}

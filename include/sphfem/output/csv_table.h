#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace sphfem
{
/// A number as sphfem's CSV files write it: all 17 significant digits, so that a reader
/// recovers the double exactly.
std::string csv_number(double value);

/// Whether some row of `csv` holds one of `values` in its column `key` (false if it has no
/// such column).
bool column_holds_any(const std::string& csv,
                      const std::string& key,
                      const std::set<std::string>& values);

/// `csv` (a table as CsvTable writes it) with `columns` inserted after its column `key`, each
/// row taking the values `values_of` holds for its key ("" for a key it does not hold). A
/// column whose name the table has already is named "<key>_<name>". `csv` is returned as it is
/// if it has no column `key`; its blank lines (between the blocks of a table gnuplot reads by
/// index) and rows too short to hold `key` stay as they are.
std::string with_columns_after(const std::string& csv,
                               const std::string& key,
                               const std::vector<std::string>& columns,
                               const std::map<std::string, std::vector<std::string>>& values_of);

/// `csv` with `columns` in front of its own, every row holding `values` in them (blank lines
/// stay blank). A column whose name the table has already is named "run_<name>".
std::string with_leading_columns(const std::string& csv,
                                 const std::vector<std::string>& columns,
                                 const std::vector<std::string>& values);

/// A comma-separated table with a header line; numbers as csv_number() writes them.
class CsvTable
{
public:
  explicit CsvTable(std::vector<std::string> columns);

  /// Starts a row; fill it with add() in the order of the columns.
  CsvTable& new_row();
  CsvTable& add(const std::string& text);
  CsvTable& add(double value);
  CsvTable& add(unsigned int value);

  std::string str() const;

private:
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
};
} // namespace sphfem

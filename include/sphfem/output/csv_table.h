#pragma once

#include <string>
#include <vector>

namespace sphfem
{
/// A comma-separated table with a header line; numbers keep all 17 significant digits so
/// that a reader recovers the doubles exactly.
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

#include <sphfem/output/csv_table.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>

namespace sphfem
{
CsvTable::CsvTable(std::vector<std::string> columns)
  : columns(std::move(columns))
{
}

CsvTable& CsvTable::new_row()
{
  Assert(rows.empty() || rows.back().size() == columns.size(),
         dealii::ExcMessage("the previous row is incomplete"));
  rows.emplace_back();
  return *this;
}

CsvTable& CsvTable::add(const std::string& text)
{
  Assert(!rows.empty() && rows.back().size() < columns.size(),
         dealii::ExcMessage("call new_row() first, and add one value per column"));
  Assert(text.find_first_of(",\"\n") == std::string::npos,
         dealii::ExcMessage("CSV fields here never need quoting"));
  rows.back().push_back(text);
  return *this;
}

std::string csv_number(const double value)
{
  std::ostringstream text;
  text << std::setprecision(std::numeric_limits<double>::max_digits10) << value;
  return text.str();
}

CsvTable& CsvTable::add(const double value)
{
  return add(csv_number(value));
}

CsvTable& CsvTable::add(const unsigned int value)
{
  return add(std::to_string(value));
}

std::string CsvTable::str() const
{
  std::ostringstream out;
  for (std::size_t i = 0; i < columns.size(); ++i)
    out << (i ? "," : "") << columns[i];
  out << '\n';
  for (const auto& row : rows)
  {
    for (std::size_t i = 0; i < row.size(); ++i)
      out << (i ? "," : "") << row[i];
    out << '\n';
  }
  return out.str();
}

namespace
{
std::vector<std::string> fields_of(const std::string& line)
{
  std::vector<std::string> fields;
  std::size_t begin = 0;
  for (std::size_t comma = line.find(','); comma != std::string::npos;
       begin = comma + 1, comma = line.find(',', begin))
    fields.push_back(line.substr(begin, comma - begin));
  fields.push_back(line.substr(begin));
  return fields;
}

std::string line_of(const std::vector<std::string>& fields)
{
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i)
    line += (i ? "," : "") + fields[i];
  return line;
}
} // namespace

bool column_holds_any(const std::string& csv,
                      const std::string& key,
                      const std::set<std::string>& values)
{
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line))
    return false;
  const std::vector<std::string> header = fields_of(line);
  const auto key_position = std::find(header.begin(), header.end(), key);
  if (key_position == header.end())
    return false;
  const std::size_t k = key_position - header.begin();
  while (std::getline(in, line))
  {
    const std::vector<std::string> fields = fields_of(line);
    if (k < fields.size() && values.count(fields[k]))
      return true;
  }
  return false;
}

std::string with_columns_after(const std::string& csv,
                               const std::string& key,
                               const std::vector<std::string>& columns,
                               const std::map<std::string, std::vector<std::string>>& values_of)
{
  std::istringstream in(csv);
  std::string line;
  if (columns.empty() || !std::getline(in, line))
    return csv;
  std::vector<std::string> header = fields_of(line);
  const auto key_position = std::find(header.begin(), header.end(), key);
  if (key_position == header.end())
    return csv;
  const std::size_t k = key_position - header.begin();
  std::vector<std::string> names;
  for (const auto& column : columns)
    names.push_back(std::find(header.begin(), header.end(), column) == header.end()
                        ? column
                        : key + "_" + column);
  header.insert(header.begin() + k + 1, names.begin(), names.end());
  std::ostringstream out;
  out << line_of(header) << '\n';
  const std::vector<std::string> none(columns.size());
  while (std::getline(in, line))
  {
    // A blank line (between gnuplot's blocks) stays blank.
    std::vector<std::string> fields = fields_of(line);
    if (line.empty() || fields.size() <= k)
    {
      out << line << '\n';
      continue;
    }
    const auto values = values_of.find(fields[k]);
    const auto& inserted = values == values_of.end() ? none : values->second;
    fields.insert(fields.begin() + k + 1, inserted.begin(), inserted.end());
    out << line_of(fields) << '\n';
  }
  return out.str();
}

std::string with_leading_columns(const std::string& csv,
                                 const std::vector<std::string>& columns,
                                 const std::vector<std::string>& values)
{
  std::istringstream in(csv);
  std::string line;
  if (columns.empty() || !std::getline(in, line))
    return csv;
  const std::vector<std::string> header = fields_of(line);
  std::vector<std::string> names;
  for (const auto& column : columns)
    names.push_back(
        std::find(header.begin(), header.end(), column) == header.end() ? column : "run_" + column);
  std::ostringstream out;
  out << line_of(names) << ',' << line << '\n';
  const std::string leading = line_of(values);
  while (std::getline(in, line))
    if (line.empty())
      out << '\n';
    else
      out << leading << ',' << line << '\n';
  return out.str();
}
} // namespace sphfem

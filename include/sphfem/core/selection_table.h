#pragma once

#include <sphfem/core/input_error.h>

#include <deal.II/base/patterns.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// The allowed values of a selection entry and what each one means: the one table from which
/// the entry's pattern, its reading and its printing all come, so that no unmatched string
/// can silently become a default.
template <typename Value>
class SelectionTable
{
public:
  SelectionTable(std::initializer_list<std::pair<std::string, Value>> entries)
    : entries(entries)
  {
  }

  /// "a|b|c", for Patterns::Selection.
  std::string names() const
  {
    std::string joined;
    for (const auto& [name, value] : entries)
      joined += (joined.empty() ? "" : "|") + name;
    return joined;
  }

  dealii::Patterns::Selection pattern() const { return dealii::Patterns::Selection(names()); }

  /// The value of `name`; InputError naming the allowed names otherwise.
  Value value(const std::string& name) const
  {
    for (const auto& [known, value] : entries)
      if (known == name)
        return value;
    throw InputError("'" + name + "' is not allowed; allowed: " + names());
  }

  const std::string& name(const Value value) const
  {
    for (const auto& entry : entries)
      if (entry.second == value)
        return entry.first;
    throw std::logic_error("a value without a name in a selection table");
  }

private:
  std::vector<std::pair<std::string, Value>> entries;
};
} // namespace sphfem

#include <sphfem/core/boundary_condition.h>
#include <sphfem/core/boundary_parts.h>
#include <sphfem/core/static_problem.h>

#include <deal.II/base/utilities.h>

namespace sphfem
{
namespace
{
std::string trim(const std::string& text)
{
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string::npos)
    return "";
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}
} // namespace

template <typename Value>
std::vector<Value> parse_boundary_parts(const std::string& entry,
                                        const std::string& text,
                                        const std::vector<std::string>& parts,
                                        const SelectionTable<Value>& values,
                                        const Value unnamed)
{
  const std::string context = "entry '" + entry + "' = '" + text + "'";
  const auto value = [&](const std::string& name) {
    try
    {
      return values.value(trim(name));
    }
    catch (const InputError& error)
    {
      throw InputError(context + ": " + error.what());
    }
  };
  if (text.find(':') == std::string::npos)
    return std::vector<Value>(parts.size(), value(text));

  std::string allowed_parts;
  for (const auto& part : parts)
    allowed_parts += (allowed_parts.empty() ? "" : ", ") + part;
  std::vector<Value> result(parts.size(), unnamed);
  std::vector<bool> named(parts.size(), false);
  for (const auto& item : dealii::Utilities::split_string_list(text, ','))
  {
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw InputError(context + ": '" + item + "' is not 'part: value'");
    const std::string part = trim(item.substr(0, colon));
    unsigned int index = 0;
    while (index < parts.size() && parts[index] != part)
      ++index;
    if (index == parts.size())
      throw InputError(context + ": this domain has no part '" + part + "'; its parts are " +
                       allowed_parts);
    if (named[index])
      throw InputError(context + ": part '" + part + "' is named twice");
    named[index] = true;
    result[index] = value(item.substr(colon + 1));
  }
  return result;
}

template std::vector<BoundaryCondition>
parse_boundary_parts(const std::string&,
                     const std::string&,
                     const std::vector<std::string>&,
                     const SelectionTable<BoundaryCondition>&,
                     BoundaryCondition);
template std::vector<BoundaryKind> parse_boundary_parts(const std::string&,
                                                        const std::string&,
                                                        const std::vector<std::string>&,
                                                        const SelectionTable<BoundaryKind>&,
                                                        BoundaryKind);
} // namespace sphfem

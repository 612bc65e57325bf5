#include <sphfem/core/input_error.h>
#include <sphfem/core/method_sweep.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <limits>
#include <regex>
#include <set>

namespace sphfem
{
namespace
{
std::vector<std::string> split(const std::string& text, const char separator)
{
  std::vector<std::string> parts;
  std::size_t begin = 0;
  for (std::size_t end = text.find(separator); end != std::string::npos;
       begin = end + 1, end = text.find(separator, begin))
    parts.push_back(dealii::Utilities::trim(text.substr(begin, end - begin)));
  parts.push_back(dealii::Utilities::trim(text.substr(begin)));
  return parts;
}

std::string lower_case_with(const std::string& entry, const char space)
{
  std::string name;
  for (const char c : entry)
    name += c == ' ' ? space : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

/// "Entry" or "Entry as short" -> (entry, short name).
std::pair<std::string, std::string> entry_and_short_name(const std::string& head)
{
  static const std::regex with_short_name("(.*\\S)\\s+as\\s+(\\S+)");
  std::smatch match;
  if (std::regex_match(head, match, with_short_name))
    return {match[1], match[2]};
  return {head, lower_case_with(head, '-')};
}
} // namespace

std::vector<SweptEntry> parse_sweep(const std::string& text)
{
  static const std::regex short_name_pattern("[A-Za-z0-9_.+-]+");
  std::vector<SweptEntry> sweep;
  if (dealii::Utilities::trim(text).empty())
    return sweep;
  std::set<std::string> entries, short_names;
  for (const auto& part : split(text, ';'))
  {
    const auto colon = part.find(':');
    if (colon == std::string::npos)
      throw InputError("entry 'Sweep': '" + part +
                       "' has no ':'; write 'Entry: value, value, ...', the entries separated "
                       "by ';', e.g. 'Smoothing length ratio as h: 1.5, 2; Kernel: "
                       "cubic-spline, wendland-c2'");
    const auto [entry, short_name] =
        entry_and_short_name(dealii::Utilities::trim(part.substr(0, colon)));
    const std::string where = "entry 'Sweep', '" + entry + "': ";
    if (entry.empty())
      throw InputError("entry 'Sweep': '" + part + "' names no entry before ':'");
    if (entry == "Kind" || entry == "Sweep")
      throw InputError(where + "cannot be swept; to compare kinds, list one label per kind in "
                               "'Methods'");
    if (!std::regex_match(short_name, short_name_pattern))
      throw InputError(where + "its name in the labels, '" + short_name +
                       "', may use letters, digits, '_', '.', '+' and '-'; give one with "
                       "'" +
                       entry + " as <name>'");
    if (!entries.insert(entry).second)
      throw InputError(where + "is swept twice; give all its values in one list");
    if (!short_names.insert(short_name).second)
      throw InputError(where + "its name in the labels, '" + short_name +
                       "', is that of another swept entry; the labels would collide");
    SweptEntry swept{entry, short_name, {}};
    const std::string values = part.substr(colon + 1);
    if (dealii::Utilities::trim(values).empty())
      throw InputError(where + "the list of values is empty");
    std::set<std::string> seen;
    for (const auto& value : split(values, ','))
    {
      if (value.empty())
        throw InputError(where + "an empty value in '" + dealii::Utilities::trim(values) + "'");
      if (value.find_first_of("[]=\"") != std::string::npos)
        throw InputError(where + "value '" + value +
                         "' holds a character that a label cannot ('[', ']', '=', '\"')");
      if (!seen.insert(value).second)
        throw InputError(where + "value '" + value +
                         "' is listed twice; the two configurations would have one label");
      swept.values.push_back(value);
    }
    sweep.push_back(std::move(swept));
  }
  return sweep;
}

std::size_t sweep_size(const std::vector<SweptEntry>& sweep)
{
  // Saturates rather than wraps, so that a limit on it holds for any sweep.
  std::size_t size = 1;
  for (const auto& swept : sweep)
    size = swept.values.size() > std::numeric_limits<std::size_t>::max() / size
               ? std::numeric_limits<std::size_t>::max()
               : size * swept.values.size();
  return size;
}

std::vector<SweepPoint> expand_sweep(const std::string& base_label,
                                     const std::vector<SweptEntry>& sweep)
{
  std::vector<SweepPoint> points;
  std::vector<std::size_t> choice(sweep.size(), 0);
  for (std::size_t p = 0; p < sweep_size(sweep); ++p)
  {
    SweepPoint point;
    std::string parts;
    for (std::size_t e = 0; e < sweep.size(); ++e)
    {
      const std::string& value = sweep[e].values[choice[e]];
      parts += (e ? ";" : "") + sweep[e].short_name + "=" + value;
      point.values.emplace_back(sweep[e].entry, value);
    }
    point.label = sweep.empty() ? base_label : base_label + "[" + parts + "]";
    points.push_back(std::move(point));
    // The next choice: the last entry varies fastest.
    for (std::size_t e = sweep.size(); e-- > 0;)
    {
      if (++choice[e] < sweep[e].values.size())
        break;
      choice[e] = 0;
    }
  }
  return points;
}

std::string swept_column(const std::string& entry)
{
  return lower_case_with(entry, '_');
}
} // namespace sphfem

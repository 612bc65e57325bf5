#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/parameter_file.h>

#include <deal.II/base/parameter_handler.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

namespace sphfem
{
namespace
{
using json = nlohmann::json;

std::string join(const std::vector<std::string>& items, const std::string& separator)
{
  std::string joined;
  for (const auto& item : items)
    joined += (joined.empty() ? "" : separator) + item;
  return joined;
}

bool is_entry(const json& node)
{
  return node.is_object() && node.contains("value");
}

/// The declared node at `path` (subsection names), or nullptr.
const json* declared_node(const json& declared, const std::vector<std::string>& path)
{
  const json* node = &declared;
  for (const auto& name : path)
  {
    if (!node->is_object() || !node->contains(name))
      return nullptr;
    node = &(*node)[name];
  }
  return node;
}

/// "entries: a, b; subsections: c, d" for the declared subsection at `path`.
std::string allowed_here(const json& declared, const std::vector<std::string>& path)
{
  const json* node = declared_node(declared, path);
  if (node == nullptr)
    return "(nothing: the enclosing subsection is unknown)";
  std::vector<std::string> entries, subsections;
  for (const auto& [name, child] : node->items())
    (is_entry(child) ? entries : subsections).push_back("'" + name + "'");
  std::string text = "entries " + (entries.empty() ? std::string("(none)") : join(entries, ", "));
  if (!subsections.empty())
    text += "; subsections " + join(subsections, ", ");
  return text;
}

std::string path_name(const std::vector<std::string>& path, const std::string& last = "")
{
  std::vector<std::string> parts = path;
  if (!last.empty())
    parts.push_back(last);
  return join(parts, "/");
}

/// The subsection a .prm file is in just before `line` (1-based), as deal.II reads it.
std::vector<std::string> subsection_path_at(const std::string& filename, const int line)
{
  std::ifstream in(filename);
  std::vector<std::string> path;
  std::string text;
  for (int number = 1; number < line && std::getline(in, text); ++number)
  {
    text = one_line(text.substr(0, text.find('#')));
    if (text.rfind("subsection ", 0) == 0)
      path.push_back(text.substr(11));
    else if ((text == "end" || text == "END") && !path.empty())
      path.pop_back();
  }
  return path;
}

/// Turns deal.II's message for a line of a .prm file into one line that says what is allowed.
std::string explain_prm_error(const std::string& message,
                              const std::string& filename,
                              const dealii::ParameterHandler& prm)
{
  static const std::regex pattern_mismatch(
      R"(Line <(\d+)> of file <.*?>: The entry value (.*) for the entry named (.*) does not )"
      R"(match the given pattern: (.*))");
  static const std::regex unknown_subsection(
      R"(Line <(\d+)> of file <.*?: There is no such subsection to be entered: (.*))");
  static const std::regex unknown_entry(
      R"(Line <(\d+)> of file <.*?>: No entry with name <(.*)> was declared in the current )"
      R"(subsection\.)");
  static const std::regex other_line(R"(Line <(\d+)> of file <.*?>: (.*))");

  const json declared = json::parse(declared_parameters_as_json(prm));
  std::smatch match;
  if (std::regex_match(message, match, pattern_mismatch))
  {
    const int line = std::stoi(match[1]);
    return filename + ":" + match[1].str() + ": entry '" +
           path_name(subsection_path_at(filename, line), match[3]) + "' = '" + match[2].str() +
           "' is not allowed; allowed: " + match[4].str();
  }
  if (std::regex_match(message, match, unknown_subsection))
  {
    // The name is read off the file: deal.II's message joins the path with dots, which
    // labels may contain.
    const int line = std::stoi(match[1]);
    const auto path = subsection_path_at(filename, line);
    return filename + ":" + match[1].str() + ": unknown subsection '" +
           path_name(subsection_path_at(filename, line + 1)) +
           "'; allowed here: " + allowed_here(declared, path);
  }
  if (std::regex_match(message, match, unknown_entry))
  {
    const int line = std::stoi(match[1]);
    const auto path = subsection_path_at(filename, line);
    return filename + ":" + match[1].str() + ": unknown entry '" + path_name(path, match[2]) +
           "'; allowed here: " + allowed_here(declared, path);
  }
  if (std::regex_match(message, match, other_line))
    return filename + ":" + match[1].str() + ": " + match[2].str();
  if (message.find("unequal numbers of 'subsection' and 'end'") != std::string::npos)
    return filename + ": every 'subsection' line needs a matching 'end' line";
  return filename + ": " + message;
}

/// The text of a .prm file with the lines of the top-level subsections `ignored` blanked
/// out, so that the other lines keep their numbers.
std::string prm_without(const std::string& filename, const std::set<std::string>& ignored)
{
  std::ifstream in(filename);
  std::ostringstream kept;
  std::string line;
  int depth = 0;
  bool skipping = false;
  while (std::getline(in, line))
  {
    const std::string text = one_line(line.substr(0, line.find('#')));
    const bool opens = text.rfind("subsection ", 0) == 0;
    const bool closes = text == "end" || text == "END";
    if (opens && depth == 0 && ignored.count(text.substr(11)) > 0)
      skipping = true;
    depth += opens ? 1 : closes ? -1 : 0;
    kept << (skipping ? "" : line) << '\n';
    if (skipping && closes && depth == 0)
      skipping = false;
  }
  return kept.str();
}

void read_prm(dealii::ParameterHandler& prm,
              const std::string& filename,
              const bool skip_undefined,
              const std::set<std::string>& ignored)
{
  try
  {
    if (ignored.empty())
      prm.parse_input(filename, "", skip_undefined, false);
    else
    {
      std::istringstream text(prm_without(filename, ignored));
      prm.parse_input(text, filename, "", skip_undefined);
    }
  }
  catch (const dealii::ExceptionBase& error)
  {
    throw InputError(explain_prm_error(one_line(error), filename, prm));
  }
}

std::string json_value_as_string(const json& value)
{
  if (value.is_string())
    return value.get<std::string>();
  if (value.is_boolean())
    return value.get<bool>() ? "true" : "false";
  return value.dump();
}

/// Sets every entry of `input` that `declared` knows, subsection by subsection.
void set_from_json(dealii::ParameterHandler& prm,
                   const json& input,
                   const json& declared,
                   std::vector<std::string>& path,
                   const std::string& filename,
                   const bool skip_undefined)
{
  if (!input.is_object())
    throw InputError(filename + ": '" + path_name(path) +
                     "' must be a JSON object of entries and subsections");
  for (const auto& [name, value] : input.items())
  {
    const json* known = declared_node(declared, path);
    if (known == nullptr || !known->contains(name))
    {
      if (skip_undefined)
        continue;
      throw InputError(filename + ": unknown entry or subsection '" + path_name(path, name) +
                       "'; allowed here: " + allowed_here(declared, path));
    }
    const json& declaration = (*known)[name];
    if (is_entry(declaration))
    {
      const std::string text = json_value_as_string(
          value.is_object() && value.contains("value") ? value["value"] : value);
      for (const auto& subsection : path)
        prm.enter_subsection(subsection);
      try
      {
        prm.set(name, text);
      }
      catch (const dealii::ExceptionBase&)
      {
        throw InputError(
            filename + ": entry '" + path_name(path, name) + "' = '" + text +
            "' is not allowed; allowed: " + declaration["pattern_description"].get<std::string>());
      }
      for (std::size_t i = 0; i < path.size(); ++i)
        prm.leave_subsection();
    }
    else
    {
      path.push_back(name);
      set_from_json(prm, value, declared, path, filename, skip_undefined);
      path.pop_back();
    }
  }
}

json parse_json_file(const std::string& filename)
{
  std::ifstream in(filename);
  try
  {
    return json::parse(in);
  }
  catch (const json::parse_error& error)
  {
    throw InputError(filename + ": not valid JSON: " + error.what());
  }
}

void read_json(dealii::ParameterHandler& prm,
               const std::string& filename,
               const bool skip_undefined,
               const std::set<std::string>& ignored)
{
  json input = parse_json_file(filename);
  if (input.is_object())
    for (const auto& name : ignored)
      input.erase(name);
  const json declared = json::parse(declared_parameters_as_json(prm));
  std::vector<std::string> path;
  set_from_json(prm, input, declared, path, filename, skip_undefined);
}

bool ends_with(const std::string& text, const std::string& suffix)
{
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}
} // namespace

std::vector<std::string> entries_changed_from_defaults(const dealii::ParameterHandler& prm,
                                                       const std::vector<std::string>& path)
{
  const json declared = json::parse(declared_parameters_as_json(prm));
  const json* node = declared_node(declared, path);
  std::vector<std::string> changed;
  if (node == nullptr)
    return changed;
  for (const auto& [name, child] : node->items())
    if (is_entry(child) && child.contains("default_value") &&
        child["value"] != child["default_value"])
      changed.push_back("'" + path_name(path, name) + "'");
  return changed;
}

std::map<std::string, std::string> declared_entries(const dealii::ParameterHandler& prm,
                                                    const std::vector<std::string>& path)
{
  const json declared = json::parse(declared_parameters_as_json(prm));
  const json* node = declared_node(declared, path);
  std::map<std::string, std::string> entries;
  if (node != nullptr)
    for (const auto& [name, child] : node->items())
      if (is_entry(child))
        entries[name] = child.value("pattern_description", std::string());
  return entries;
}

std::string declared_parameters_as_json(const dealii::ParameterHandler& prm)
{
  std::ostringstream out;
  prm.print_parameters(out, dealii::ParameterHandler::JSON);
  return out.str();
}

namespace
{
void check_readable(const std::string& filename)
{
  if (!ends_with(filename, ".json") && !ends_with(filename, ".prm"))
    throw InputError(filename + ": a parameter file must end in .prm or .json");
  if (!std::ifstream(filename))
    throw InputError(filename + ": cannot open the parameter file (missing or unreadable)");
}
} // namespace

void read_parameter_file(dealii::ParameterHandler& prm,
                         const std::string& filename,
                         const bool skip_undefined,
                         const std::set<std::string>& ignored_subsections)
{
  check_readable(filename);
  if (ends_with(filename, ".json"))
    read_json(prm, filename, skip_undefined, ignored_subsections);
  else
    read_prm(prm, filename, skip_undefined, ignored_subsections);
}

std::vector<std::string> top_level_subsections(const std::string& filename)
{
  check_readable(filename);
  std::vector<std::string> names;
  if (ends_with(filename, ".json"))
  {
    const json input = parse_json_file(filename);
    if (input.is_object())
      for (const auto& [name, value] : input.items())
        if (value.is_object() && !is_entry(value))
          names.push_back(name);
    return names;
  }
  std::ifstream in(filename);
  std::string line;
  int depth = 0;
  while (std::getline(in, line))
  {
    const std::string text = one_line(line.substr(0, line.find('#')));
    if (text.rfind("subsection ", 0) == 0)
    {
      if (depth == 0)
        names.push_back(text.substr(11));
      ++depth;
    }
    else if ((text == "end" || text == "END") && depth > 0)
      --depth;
  }
  return names;
}

std::string unconvertible_value_message(const std::string& message, const std::string& filename)
{
  static const std::regex conversion(
      R"(.*Can't convert the parameter value <(.*)> for entry <(.*)> to (a|an) (.*)\.?)");
  std::smatch match;
  if (!std::regex_match(message, match, conversion))
    return "";
  const std::string value = match[1], entry = match[2];
  std::string type = match[4];
  if (!type.empty() && type.back() == '.')
    type.pop_back();
  // The entry's line, where the file is a .prm file that sets it with this value.
  std::string where = filename + ": entry '" + entry + "'";
  if (ends_with(filename, ".prm"))
  {
    std::ifstream in(filename);
    std::string line;
    static const std::regex setting(R"(\s*set\s+(.*?)\s*=\s*(.*?)\s*)");
    for (int number = 1; std::getline(in, line); ++number)
    {
      std::smatch set;
      const std::string text = line.substr(0, line.find('#'));
      if (std::regex_match(text, set, setting) && set[1] == entry && set[2] == value)
      {
        where = filename + ":" + std::to_string(number) + ": entry '" +
                path_name(subsection_path_at(filename, number), entry) + "'";
        break;
      }
    }
  }
  return where + " = '" + value + "' cannot be represented as " + type +
         (type.find("double") != std::string::npos
              ? " (a double must be 0 or of magnitude between 2.2e-308 and 1.8e308)"
              : "");
}
} // namespace sphfem

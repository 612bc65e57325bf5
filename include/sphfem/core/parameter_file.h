#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// Reads `filename` (.prm, or .json) into `prm`. With `skip_undefined`, entries and
/// subsections that `prm` does not declare are ignored (the first passes of the reading of
/// method configurations); the top-level subsections `ignored_subsections` are ignored always.
/// Throws InputError with one line naming the file, the line or entry and what is allowed.
void read_parameter_file(dealii::ParameterHandler& prm,
                         const std::string& filename,
                         bool skip_undefined,
                         const std::set<std::string>& ignored_subsections = {});

/// The names of the subsections at the top level of a parameter file, in order.
std::vector<std::string> top_level_subsections(const std::string& filename);

/// For deal.II's message that a value matching its pattern cannot be converted (a double such
/// as 1e-308, below the smallest normal one): one line naming the file, the line and the
/// entry. Empty if `message` is not that message.
std::string unconvertible_value_message(const std::string& message, const std::string& filename);

/// The entries of the subsection at `path` (subsection names from the top level) whose values
/// differ from their defaults, as 'path/entry'; empty if there is no such subsection.
std::vector<std::string> entries_changed_from_defaults(const dealii::ParameterHandler& prm,
                                                       const std::vector<std::string>& path);

/// The entries declared in the subsection at `path`, each with the text of its pattern; empty
/// if there is no such subsection.
std::map<std::string, std::string> declared_entries(const dealii::ParameterHandler& prm,
                                                    const std::vector<std::string>& path);

/// The entries of `prm` as an annotated JSON tree (deal.II's ParameterHandler::JSON style).
std::string declared_parameters_as_json(const dealii::ParameterHandler& prm);
} // namespace sphfem

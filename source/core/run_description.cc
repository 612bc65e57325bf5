#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_file.h>
#include <sphfem/core/run_description.h>

#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <ostream>
#include <regex>
#include <set>
#include <sstream>

namespace sphfem
{
namespace
{
std::string method_subsection(const std::string& label)
{
  return "Method " + label;
}

/// "cspm, fem, ..." for messages.
std::string method_kinds_list()
{
  std::string kinds = MethodRegistry::selection();
  for (std::size_t bar = kinds.find('|'); bar != std::string::npos; bar = kinds.find('|', bar))
    kinds.replace(bar, 1, ", ");
  return kinds;
}
std::string study_subsection(const std::string& name)
{
  return "Study " + name;
}

/// Everything but the method configurations, whose entries depend on their kinds.
void declare_run_parameters(dealii::ParameterHandler& prm, const std::string& default_methods)
{
  declare_entry(prm, "Output directory", "output", dealii::Patterns::Anything(),
                "Directory for the results (relative to the working directory); created "
                "if missing. A run refuses a directory holding results of a different "
                "parameter file unless Overwrite is true.");
  declare_entry(prm, "Overwrite", "false", dealii::Patterns::Bool(),
                "Replace the results of a different parameter file in the output "
                "directory (the files its run.json lists).");
  declare_entry(prm, "Study", "spectrum",
                dealii::Patterns::MultipleSelection(StudyRegistry::selection()),
                "Comma-separated studies to run, each on every method configuration:" +
                    StudyRegistry::documentation());
  declare_entry(prm, "Methods", default_methods,
                dealii::Patterns::List(dealii::Patterns::Anything()),
                "Comma-separated labels of the method configurations to compare. Each label "
                "needs a 'subsection Method <label>' with 'set Kind = ...' and that kind's "
                "entries; labels use letters, digits, '_', '.', '+' and '-'.");
  Bar::declare_parameters(prm);
  StaticProblem::declare_parameters(prm);
  for (const auto& [name, study] : StudyRegistry::entries())
  {
    prm.enter_subsection(study_subsection(name));
    study.declare_parameters(prm);
    prm.leave_subsection();
  }
}

void declare_method(dealii::ParameterHandler& prm,
                    const std::string& label,
                    const std::string& kind)
{
  prm.enter_subsection(method_subsection(label));
  declare_entry(prm, "Kind", kind, dealii::Patterns::Selection(MethodRegistry::selection()),
                "The method kind of this configuration:" + MethodRegistry::documentation());
  MethodRegistry::find(kind)->declare_parameters(prm);
  prm.leave_subsection();
}

std::vector<std::string> method_labels(dealii::ParameterHandler& prm, const std::string& filename)
{
  static const std::regex label_pattern("[A-Za-z0-9_.+-]+");
  const auto labels = dealii::Utilities::split_string_list(prm.get("Methods"));
  if (labels.empty())
    throw InputError(filename + ": entry 'Methods' is empty; list the labels of the method "
                                "configurations to compare, e.g. 'set Methods = fem-p1'");
  std::set<std::string> seen;
  for (const auto& label : labels)
  {
    if (!std::regex_match(label, label_pattern))
      throw InputError(filename + ": entry 'Methods': label '" + label +
                       "' is not allowed; labels use letters, digits, '_', '.', '+' and '-'");
    if (!seen.insert(label).second)
      throw InputError(filename + ": entry 'Methods': label '" + label + "' is listed twice");
  }
  return labels;
}

std::vector<std::string> method_kinds(const std::string& filename,
                                      const std::vector<std::string>& labels)
{
  dealii::ParameterHandler prm;
  declare_run_parameters(prm, "");
  for (const auto& label : labels)
  {
    prm.enter_subsection(method_subsection(label));
    prm.declare_entry("Kind", "", dealii::Patterns::Anything());
    prm.leave_subsection();
  }
  read_parameter_file(prm, filename, true);

  std::vector<std::string> kinds;
  for (const auto& label : labels)
  {
    prm.enter_subsection(method_subsection(label));
    const std::string kind = prm.get("Kind");
    prm.leave_subsection();
    if (kind.empty())
      throw InputError(filename + ": method '" + label +
                       "' is listed in 'Methods' but has no 'subsection " +
                       method_subsection(label) +
                       "' with 'set Kind = ...' (kinds: " + method_kinds_list() + ")");
    if (MethodRegistry::find(kind) == nullptr)
      throw InputError(filename + ": entry '" + method_subsection(label) + "/Kind' = '" + kind +
                       "' is not a method kind; allowed: " + method_kinds_list());
    kinds.push_back(kind);
  }
  return kinds;
}
} // namespace

RunDescription RunDescription::from_file(const std::string& filename)
{
  // Pass 1: the labels.
  std::vector<std::string> labels;
  {
    dealii::ParameterHandler prm;
    declare_run_parameters(prm, "");
    read_parameter_file(prm, filename, true);
    labels = method_labels(prm, filename);
  }
  // Pass 2: the kind of each label.
  const std::vector<std::string> kinds = method_kinds(filename, labels);

  // Pass 3: everything, strictly.
  dealii::ParameterHandler prm;
  declare_run_parameters(prm, "");
  for (std::size_t i = 0; i < labels.size(); ++i)
    declare_method(prm, labels[i], kinds[i]);
  read_parameter_file(prm, filename, false);

  RunDescription run;
  run.parameter_file = filename;
  try
  {
    run.output_directory = prm.get("Output directory");
    if (run.output_directory.empty())
      throw InputError("entry 'Output directory' is empty; name a directory for the results");
    run.overwrite = prm.get_bool("Overwrite");
    run.bar = Bar::from_parameters(prm);
    run.static_problem = StaticProblem::from_parameters(prm, run.bar);
    for (const auto& name : dealii::Utilities::split_string_list(prm.get("Study")))
    {
      StudyConfiguration study{name, StudyRegistry::find(name)->create()};
      prm.enter_subsection(study_subsection(name));
      try
      {
        study.study->parse_parameters(prm);
      }
      catch (const InputError& error)
      {
        throw InputError("subsection '" + study_subsection(name) + "': " + error.what());
      }
      prm.leave_subsection();
      run.studies.push_back(std::move(study));
    }
    for (std::size_t i = 0; i < labels.size(); ++i)
    {
      MethodConfiguration configuration{labels[i], kinds[i],
                                        MethodRegistry::find(kinds[i])->create()};
      prm.enter_subsection(method_subsection(labels[i]));
      try
      {
        configuration.method->parse_parameters(prm);
      }
      catch (const InputError& error)
      {
        throw InputError("subsection '" + method_subsection(labels[i]) + "': " + error.what());
      }
      prm.leave_subsection();
      run.methods.push_back(std::move(configuration));
    }
  }
  catch (const InputError& error)
  {
    throw InputError(filename + ": " + error.what());
  }

  std::ostringstream parameters;
  prm.print_parameters(parameters, dealii::ParameterHandler::PRM);
  run.parameters_prm = parameters.str();
  run.parameters_json = declared_parameters_as_json(prm);
  return run;
}

void RunDescription::print_template(std::ostream& out, const bool json)
{
  std::string all_kinds;
  for (const auto& [name, kind] : MethodRegistry::entries())
    all_kinds += (all_kinds.empty() ? "" : ", ") + name;

  dealii::ParameterHandler prm;
  declare_run_parameters(prm, all_kinds);
  for (const auto& [name, kind] : MethodRegistry::entries())
    declare_method(prm, name, name);
  prm.print_parameters(out, json ? dealii::ParameterHandler::JSON : dealii::ParameterHandler::PRM);
}
} // namespace sphfem

#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/parameter_file.h>
#include <sphfem/core/run_description.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <ostream>
#include <regex>
#include <set>
#include <sstream>

namespace sphfem
{
namespace
{
const std::string method_prefix = "Method ";

std::string method_subsection(const std::string& label)
{
  return method_prefix + label;
}

std::string study_subsection(const std::string& name)
{
  return "Study " + name;
}

/// "cspm, fem, ..." for messages.
template <int dim>
std::string method_kinds_list()
{
  std::string kinds = MethodRegistry<dim>::selection();
  for (std::size_t bar = kinds.find('|'); bar != std::string::npos; bar = kinds.find('|', bar))
    kinds.replace(bar, 1, ", ");
  return kinds;
}

void declare_dimension(dealii::ParameterHandler& prm)
{
  declare_entry(prm, "Dimension", "1", dealii::Patterns::Integer(1, 3),
                "Space dimension of the domain: 1 (a bar), 2 (a membrane) or 3. Every other "
                "entry is declared for this dimension.");
}

/// Everything but the method configurations, whose entries depend on their kinds.
template <int dim>
void declare_run_parameters(dealii::ParameterHandler& prm, const std::string& default_methods)
{
  declare_dimension(prm);
  declare_entry(prm, "Output directory", "output", dealii::Patterns::Anything(),
                "Directory for the results (relative to the working directory); created "
                "if missing. A run refuses a directory holding results of a different "
                "parameter file unless Overwrite is true.");
  declare_entry(prm, "Overwrite", "false", dealii::Patterns::Bool(),
                "Replace the results of a different parameter file in the output "
                "directory (the files its run.json lists).");
  declare_entry(prm, "Study", "spectrum",
                dealii::Patterns::MultipleSelection(StudyRegistry<dim>::selection()),
                "Comma-separated studies to run, each on every method configuration:" +
                    StudyRegistry<dim>::documentation());
  declare_entry(prm, "Methods", default_methods,
                dealii::Patterns::List(dealii::Patterns::Anything()),
                "Comma-separated labels of the method configurations to compare. Each label "
                "needs a 'subsection Method <label>' with 'set Kind = ...' and that kind's "
                "entries; labels use letters, digits, '_', '.', '+' and '-'. A method "
                "subsection whose label is not listed here is ignored (switched off).");
  Domain<dim>::declare_parameters(prm);
  StaticProblem<dim>::declare_parameters(prm);
  for (const auto& [name, study] : StudyRegistry<dim>::entries())
  {
    prm.enter_subsection(study_subsection(name));
    study.declare_parameters(prm);
    prm.leave_subsection();
  }
}

template <int dim>
void declare_method(dealii::ParameterHandler& prm,
                    const std::string& label,
                    const std::string& kind)
{
  prm.enter_subsection(method_subsection(label));
  declare_entry(prm, "Kind", kind, dealii::Patterns::Selection(MethodRegistry<dim>::selection()),
                "The method kind of this configuration:" + MethodRegistry<dim>::documentation());
  MethodRegistry<dim>::find(kind)->declare_parameters(prm);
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

/// The method subsections of the file whose labels are not in `labels`.
std::vector<std::string> unlisted_labels(const std::string& filename,
                                         const std::vector<std::string>& labels)
{
  std::vector<std::string> unlisted;
  for (const auto& name : top_level_subsections(filename))
    if (name.rfind(method_prefix, 0) == 0)
    {
      const std::string label = name.substr(method_prefix.size());
      if (std::find(labels.begin(), labels.end(), label) == labels.end() &&
          std::find(unlisted.begin(), unlisted.end(), label) == unlisted.end())
        unlisted.push_back(label);
    }
  return unlisted;
}

template <int dim>
std::vector<std::string> method_kinds(const std::string& filename,
                                      const std::vector<std::string>& labels,
                                      const std::set<std::string>& ignored)
{
  dealii::ParameterHandler prm;
  declare_run_parameters<dim>(prm, "");
  for (const auto& label : labels)
  {
    prm.enter_subsection(method_subsection(label));
    prm.declare_entry("Kind", "", dealii::Patterns::Anything());
    prm.leave_subsection();
  }
  read_parameter_file(prm, filename, true, ignored);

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
                       "' with 'set Kind = ...' (kinds: " + method_kinds_list<dim>() + ")");
    if (MethodRegistry<dim>::find(kind) == nullptr)
    {
      std::string elsewhere;
      if (dim > 1 && MethodRegistry<1>::find(kind) != nullptr)
        elsewhere = " ('" + kind + "' exists in 1D only)";
      throw InputError(filename + ": entry '" + method_subsection(label) + "/Kind' = '" + kind +
                       "' is not a method kind" +
                       (dim > 1 ? " in " + std::to_string(dim) + "D" : std::string()) + elsewhere +
                       "; allowed: " + method_kinds_list<dim>());
    }
    kinds.push_back(kind);
  }
  return kinds;
}

/// Runs `read` and turns what deal.II cannot convert (a double below the smallest normal
/// one, say) into bad input naming the file and the entry.
template <typename Read>
auto with_conversions_checked(const std::string& filename, Read&& read) -> decltype(read())
{
  try
  {
    return read();
  }
  catch (const dealii::ExceptionBase& error)
  {
    const std::string message = unconvertible_value_message(one_line(error), filename);
    if (message.empty())
      throw;
    throw InputError(message);
  }
}
} // namespace

unsigned int read_dimension(const std::string& filename)
{
  dealii::ParameterHandler prm;
  declare_dimension(prm);
  read_parameter_file(prm, filename, true);
  return prm.get_integer("Dimension");
}

template <int dim>
RunDescription<dim> RunDescription<dim>::from_file(const std::string& filename)
{
  // Pass 1: the labels, and the method subsections that are switched off.
  std::vector<std::string> labels;
  {
    dealii::ParameterHandler prm;
    declare_run_parameters<dim>(prm, "");
    read_parameter_file(prm, filename, true);
    labels = method_labels(prm, filename);
  }
  RunDescription run;
  run.parameter_file = filename;
  run.ignored_labels = unlisted_labels(filename, labels);
  std::set<std::string> ignored;
  for (const auto& label : run.ignored_labels)
    ignored.insert(method_subsection(label));

  // Pass 2: the kind of each label.
  const std::vector<std::string> kinds = method_kinds<dim>(filename, labels, ignored);

  // Pass 3: everything, strictly.
  dealii::ParameterHandler prm;
  declare_run_parameters<dim>(prm, "");
  for (std::size_t i = 0; i < labels.size(); ++i)
    declare_method<dim>(prm, labels[i], kinds[i]);
  read_parameter_file(prm, filename, false, ignored);

  const auto in_subsection = [&](const std::string& subsection, auto&& read) {
    prm.enter_subsection(subsection);
    try
    {
      read();
    }
    catch (const InputError& error)
    {
      throw InputError("subsection '" + subsection + "': " + error.what());
    }
    prm.leave_subsection();
  };
  const std::string prestress_entry = "the pre-stress of entry 'Pre-stress' in subsection "
                                      "'Equation elasticity'";
  try
  {
    with_conversions_checked(filename, [&] {
      run.output_directory = prm.get("Output directory");
      if (run.output_directory.empty())
        throw InputError("entry 'Output directory' is empty; name a directory for the results");
      run.overwrite = prm.get_bool("Overwrite");
      run.domain = Domain<dim>::from_parameters(prm);
      run.static_problem = StaticProblem<dim>::from_parameters(prm, run.domain);
      for (const auto& name : dealii::Utilities::split_string_list(prm.get("Study")))
      {
        StudyConfiguration<dim> study{name, StudyRegistry<dim>::find(name)->create()};
        in_subsection(study_subsection(name), [&] { study.study->parse_parameters(prm); });
        run.studies.push_back(std::move(study));
      }
      for (std::size_t i = 0; i < labels.size(); ++i)
      {
        MethodConfiguration<dim> configuration{labels[i], kinds[i],
                                               MethodRegistry<dim>::find(kinds[i])->create()};
        in_subsection(method_subsection(labels[i]), [&] {
          configuration.method->parse_parameters(prm);
          configuration.method->check(run.domain);
          if (run.domain.equation->prestressed() && !configuration.method->takes_prestress())
            throw InputError("kind '" + configuration.kind + "' has no linearisation about " +
                             prestress_entry +
                             "; the fem kind and the particle kinds' nested 'Elastic form' have");
        });
        run.methods.push_back(std::move(configuration));
      }
    });
    std::ostringstream parameters;
    prm.print_parameters(parameters, dealii::ParameterHandler::PRM);
    run.parameters_prm = parameters.str();
    run.parameters_json = declared_parameters_as_json(prm);
    // Every study checks its input before any of them runs (a study may read the parameters
    // the run uses).
    for (const auto& study : run.studies)
      try
      {
        if (run.domain.equation->prestressed() && !study.study->takes_prestress())
          throw InputError(
              "the study computes no spectrum, and " + prestress_entry +
              " is a state that only a load would hold; the spectrum, frequency-convergence, "
              "stability-map and dispersion studies take it");
        study.study->check(run);
      }
      catch (const InputError& error)
      {
        throw InputError("subsection '" + study_subsection(study.name) + "': " + error.what());
      }
  }
  catch (const InputError& error)
  {
    throw InputError(filename + ": " + error.what());
  }

  return run;
}

template <int dim>
void RunDescription<dim>::print_template(std::ostream& out, const bool json)
{
  std::string all_kinds;
  for (const auto& [name, kind] : MethodRegistry<dim>::entries())
    all_kinds += (all_kinds.empty() ? "" : ", ") + name;

  dealii::ParameterHandler prm;
  declare_run_parameters<dim>(prm, all_kinds);
  prm.set("Dimension", std::to_string(dim));
  for (const auto& [name, kind] : MethodRegistry<dim>::entries())
    declare_method<dim>(prm, name, name);
  prm.print_parameters(out, json ? dealii::ParameterHandler::JSON : dealii::ParameterHandler::PRM);
}

template <int dim>
void RunDescription<dim>::check_resolution(const unsigned int n, const std::string& entry) const
{
  domain.check_resolution(n, entry);
  for (const auto& configuration : methods)
    try
    {
      configuration.method->check_resolution(domain, n, entry);
    }
    catch (const InputError& error)
    {
      throw InputError("subsection 'Method " + configuration.label + "': " + error.what());
    }
}

template struct RunDescription<1>;
template struct RunDescription<2>;
template struct RunDescription<3>;
} // namespace sphfem

#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method_sweep.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/parameter_file.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_sweep.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <limits>
#include <map>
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

/// The subsection of an equation's material entries, "Equation <name>".
const std::string equation_prefix = "Equation ";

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
  declare_entry(prm, "Maximum configurations", "1000", dealii::Patterns::Integer(1),
                "The most method configurations the sweeps may expand into, over all labels, "
                "and the most runs the sweeps of the domain's, the equation's and the studies' "
                "entries may; a file asking for more is refused before anything is computed.");
  declare_entry(prm, "Skip invalid combinations", "false", dealii::Patterns::Bool(),
                "Skip a configuration of a sweep that its method's checks refuse (a support "
                "reaching across the body many times, say), listing it and the reason in the "
                "log and the summary, and in the spectrum study also one whose moment matrix "
                "turns out singular while it is assembled; false refuses the whole file.");
  declare_entry(
      prm, "Parallel configurations", "auto", parallel_configurations_names().pattern(),
      "Whether the spectrum, frequency-convergence, operator-consistency, convergence, static, "
      "dispersion, stability-map and transient studies compute independent method "
      "configurations side by side, "
      "one per core "
      "(DEAL_II_NUM_THREADS bounds the cores) or, for the spectrum study under "
      "mpirun, each whole on one rank in turn, the BLAS single-threaded in each, when "
      "every configuration is small (about 20000 unknowns, at the finest of the "
      "resolution studies' 'Resolutions'): "
      "true; false: one after another, "
      "each with the BLAS's own threads (under mpirun its rows shared between the "
      "ranks); auto: side by side when a configuration is swept. "
      "A dense solve with another number of BLAS threads differs in the last digits "
      "(1e-12 of the lowest eigenvalues), so auto keeps runs without sweeps as they "
      "were.");
  Domain<dim>::declare_parameters(prm);
  StaticProblem<dim>::declare_parameters(prm);
  for (const auto& [name, study] : StudyRegistry<dim>::entries())
  {
    prm.enter_subsection(study_subsection(name));
    study.declare_parameters(prm);
    prm.leave_subsection();
  }
  std::vector<std::string> swept_subsections{"Domain"};
  if (dim == 1)
    swept_subsections.push_back("Bar");
  for (const auto& [name, equation] : EquationRegistry<dim>::entries())
    swept_subsections.push_back(equation_prefix + name);
  for (const auto& [name, study] : StudyRegistry<dim>::entries())
    swept_subsections.push_back(study_subsection(name));
  for (const auto& subsection : swept_subsections)
  {
    prm.enter_subsection(subsection);
    declare_entry(
        prm, "Sweep", "", dealii::Patterns::Anything(),
        "Entries of this subsection to sweep, as a method subsection's 'Sweep' ('Entry [as "
        "name]: value, ...', entries separated by ';'): each point of the product of all such "
        "sweeps of the file is a run of its own, in the subdirectory '<name>=<value>,...' of "
        "'Output directory', which gets a summary of the runs and the CSV files they all wrote, "
        "joined (doc/parameter-files.md, 'Sweeps of whole runs').");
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
  declare_entry(
      prm, "Sweep", "", dealii::Patterns::Anything(),
      "Entries of this subsection to sweep: 'Entry: value, value, ...', the entries separated "
      "by ';', e.g. 'Smoothing length ratio as h: 1.5, 2, 3; Kernel: cubic-spline, "
      "wendland-c2'. The configuration becomes the Cartesian product of the values (the first "
      "entry varying slowest), each labelled '<label>[h=1.5;kernel=cubic-spline]', checked "
      "before anything runs and compared like any other. 'as <name>' names the entry in the "
      "labels (default: its name in lower case, '-' for spaces). Every CSV with a 'method' "
      "column gains a column per swept entry, named as the entry in lower case with '_' for "
      "spaces (method_ in front if the table has that column already), with each "
      "configuration's value. Values hold no ',', ';', '[', ']', '=' or '\"'; 'Kind' cannot "
      "be swept.");
  MethodRegistry<dim>::find(kind)->declare_parameters(prm);
  prm.leave_subsection();
}

/// Sets the swept entry `entry` of the subsection `prm` is in to `value`; `declared` are the
/// subsection's entries with their patterns.
void set_swept_entry(dealii::ParameterHandler& prm,
                     const std::map<std::string, std::string>& declared,
                     const std::string& entry,
                     const std::string& value)
{
  try
  {
    prm.set(entry, value);
  }
  catch (const dealii::ExceptionBase&)
  {
    throw InputError("entry 'Sweep', '" + entry + "': value '" + value +
                     "' is not allowed; allowed: " + declared.at(entry));
  }
}

/// Refuses a swept entry that `declared` (the entries of `owner`: "kind 'fem'", "this
/// subsection") does not hold.
void check_swept_entries(const std::vector<SweptEntry>& sweep,
                         const std::map<std::string, std::string>& declared,
                         const std::string& owner)
{
  for (const auto& swept : sweep)
    if (declared.count(swept.entry) == 0)
    {
      std::string entries;
      for (const auto& [name, pattern] : declared)
        if (name != "Kind" && name != "Sweep")
          entries += (entries.empty() ? "'" : ", '") + name + "'";
      throw InputError("entry 'Sweep': '" + swept.entry + "' is not an entry of " + owner +
                       "; its entries are " + entries);
    }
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

const char* const prestress_entry =
    "the pre-stress of entry 'Pre-stress' in subsection 'Equation elasticity'";

/// The method configuration of `kind` that the subsection `prm` is in sets up, parsed and
/// checked against the run's domain; throws InputError.
template <int dim>
std::unique_ptr<Method<dim>> checked_method(dealii::ParameterHandler& prm,
                                            const std::string& kind,
                                            const RunDescription<dim>& run)
{
  auto method = MethodRegistry<dim>::find(kind)->create();
  method->parse_parameters(prm);
  method->check(run.domain);
  if (run.domain.equation->prestressed() && !method->takes_prestress())
    throw InputError("kind '" + kind + "' has no linearisation about " + prestress_entry +
                     "; the fem kind and the particle kinds' nested 'Elastic form' have");
  return method;
}

/// Every method configuration of the file into `run.methods`, each sweep expanded into its
/// product, and the swept entries into `run.swept_entries`; throws InputError naming the
/// subsection and, for a swept configuration, its label.
template <int dim>
void read_method_configurations(dealii::ParameterHandler& prm,
                                const std::vector<std::string>& labels,
                                const std::vector<std::string>& kinds,
                                RunDescription<dim>& run)
{
  const auto in_method = [&](const std::string& label, auto&& read) {
    try
    {
      read();
    }
    catch (const InputError& error)
    {
      throw InputError("subsection '" + method_subsection(label) + "': " + error.what());
    }
  };
  std::vector<std::vector<SweptEntry>> sweeps(labels.size());
  std::vector<std::map<std::string, std::string>> declared(labels.size());
  std::size_t n_configurations = 0;
  for (std::size_t i = 0; i < labels.size(); ++i)
    in_method(labels[i], [&] {
      prm.enter_subsection(method_subsection(labels[i]));
      sweeps[i] = parse_sweep(prm.get("Sweep"));
      prm.leave_subsection();
      if (!sweeps[i].empty())
      {
        declared[i] = declared_entries(prm, {method_subsection(labels[i])});
        check_swept_entries(sweeps[i], declared[i], "kind '" + kinds[i] + "'");
      }
      for (const auto& swept : sweeps[i])
        if (std::find(run.swept_entries.begin(), run.swept_entries.end(), swept.entry) ==
            run.swept_entries.end())
          run.swept_entries.push_back(swept.entry);
      n_configurations = std::min(n_configurations + sweep_size(sweeps[i]),
                                  std::numeric_limits<std::size_t>::max() / 2);
    });
  const auto maximum = static_cast<std::size_t>(prm.get_integer("Maximum configurations"));
  if (n_configurations > maximum)
    throw InputError("the sweeps expand into " + std::to_string(n_configurations) +
                     " method configurations, more than entry 'Maximum configurations' = " +
                     std::to_string(maximum) + "; raise it to run them all");
  run.skip_invalid_combinations = prm.get_bool("Skip invalid combinations");
  for (std::size_t i = 0; i < labels.size(); ++i)
    in_method(labels[i], [&] {
      // A configuration that sweeps nothing still has a value in the columns of the others.
      if (declared[i].empty() && !run.swept_entries.empty())
        declared[i] = declared_entries(prm, {method_subsection(labels[i])});
      prm.enter_subsection(method_subsection(labels[i]));
      std::vector<std::string> file_values;
      for (const auto& swept : sweeps[i])
        file_values.push_back(prm.get(swept.entry));
      for (const auto& point : expand_sweep(labels[i], sweeps[i]))
      {
        for (const auto& [entry, value] : point.values)
          set_swept_entry(prm, declared[i], entry, value);
        MethodConfiguration<dim> configuration{point.label, kinds[i],     nullptr,
                                               labels[i],   point.values, {}};
        try
        {
          configuration.method = checked_method<dim>(prm, kinds[i], run);
        }
        catch (const InputError& error)
        {
          if (sweeps[i].empty())
            throw;
          if (!run.skip_invalid_combinations)
            throw InputError("configuration '" + point.label + "': " + error.what() +
                             " (set 'Skip invalid combinations = true' to run the others)");
          run.skipped.push_back({point.label, error.what()});
          continue;
        }
        for (const auto& entry : run.swept_entries)
          configuration.swept_entry_values.push_back(declared[i].count(entry) ? prm.get(entry)
                                                                              : std::string());
        run.methods.push_back(std::move(configuration));
      }
      // parameters.prm records the file's values, the sweep among them.
      for (std::size_t e = 0; e < sweeps[i].size(); ++e)
        prm.set(sweeps[i][e].entry, file_values[e]);
      prm.leave_subsection();
    });
  if (run.methods.empty())
    throw InputError("every configuration of the sweeps is invalid; the first, '" +
                     run.skipped.front().label + "': " + run.skipped.front().reason);
}

/// The subsections whose `Sweep` makes whole runs: the domain, the bar in 1D, the equation the
/// file chooses and the studies it lists.
template <int dim>
std::vector<std::string> run_swept_subsections(dealii::ParameterHandler& prm)
{
  std::vector<std::string> subsections{"Domain"};
  if (dim == 1)
    subsections.push_back("Bar");
  subsections.push_back(equation_prefix + prm.get("Equation"));
  for (const auto& name : dealii::Utilities::split_string_list(prm.get("Study")))
    subsections.push_back(study_subsection(name));
  return subsections;
}

/// Every `Sweep` of those subsections; throws InputError naming the subsection.
template <int dim>
std::vector<RunSweptEntry> run_sweeps(dealii::ParameterHandler& prm)
{
  std::vector<RunSweptEntry> entries;
  for (const auto& subsection : run_swept_subsections<dim>(prm))
  {
    prm.enter_subsection(subsection);
    const std::string text = prm.get("Sweep");
    prm.leave_subsection();
    const std::string where = "subsection '" + subsection + "': ";
    std::vector<SweptEntry> sweep;
    try
    {
      sweep = parse_sweep(text);
      if (!sweep.empty())
        check_swept_entries(sweep, declared_entries(prm, {subsection}), "this subsection");
    }
    catch (const InputError& error)
    {
      throw InputError(where + error.what());
    }
    for (auto& swept : sweep)
      entries.push_back({subsection, std::move(swept)});
  }
  return entries;
}

/// Sets the entries of one run of the sweeps outside the method subsections, each subsection's
/// `Sweep` emptied, so that parameters.prm describes that run alone.
void set_run_point(dealii::ParameterHandler& prm, const RunSweepPoint& point)
{
  for (const auto& value : point.values)
  {
    const auto declared = declared_entries(prm, {value.subsection});
    prm.enter_subsection(value.subsection);
    try
    {
      set_swept_entry(prm, declared, value.entry, value.value);
    }
    catch (const InputError& error)
    {
      throw InputError("subsection '" + value.subsection + "': " + error.what());
    }
    prm.set("Sweep", "");
    prm.leave_subsection();
  }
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
RunDescription<dim> RunDescription<dim>::from_file(const std::string& filename,
                                                   const RunSweepPoint* point)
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
  const auto record_parameters = [&] {
    std::ostringstream parameters;
    prm.print_parameters(parameters, dealii::ParameterHandler::PRM);
    run.parameters_prm = parameters.str();
    run.parameters_json = declared_parameters_as_json(prm);
  };
  try
  {
    with_conversions_checked(filename, [&] {
      run.output_directory = prm.get("Output directory");
      if (run.output_directory.empty())
        throw InputError("entry 'Output directory' is empty; name a directory for the results");
      run.overwrite = prm.get_bool("Overwrite");
      const std::vector<RunSweptEntry> run_sweep = run_sweeps<dim>(prm);
      if (point == nullptr && !run_sweep.empty())
      {
        run.run_points = expand_run_sweep(run_sweep);
        const auto maximum = static_cast<std::size_t>(prm.get_integer("Maximum configurations"));
        if (run.run_points.size() > maximum)
          throw InputError("the sweeps of the domain's, the equation's and the studies' entries "
                           "expand into " +
                           std::to_string(run.run_points.size()) +
                           " runs, more than entry 'Maximum configurations' = " +
                           std::to_string(maximum) + "; raise it to run them all");
        return;
      }
      if (point != nullptr)
      {
        set_run_point(prm, *point);
        run.point = *point;
        run.output_directory += "/" + point->label;
        // Its parameters.prm is then a file of that run alone.
        prm.set("Output directory", run.output_directory);
      }
      run.parallel_configurations =
          parallel_configurations_names().value(prm.get("Parallel configurations"));
      run.domain = Domain<dim>::from_parameters(prm);
      run.static_problem = StaticProblem<dim>::from_parameters(prm, run.domain);
      for (const auto& name : dealii::Utilities::split_string_list(prm.get("Study")))
      {
        StudyConfiguration<dim> study{name, StudyRegistry<dim>::find(name)->create()};
        in_subsection(study_subsection(name), [&] { study.study->parse_parameters(prm); });
        run.studies.push_back(std::move(study));
      }
      read_method_configurations(prm, labels, kinds, run);
      if (point != nullptr)
        for (const auto& value : point->values)
          for (const auto& entry : run.swept_entries)
            if (swept_column(entry) == swept_column(value.entry))
              throw InputError("subsection '" + value.subsection + "': entry 'Sweep', '" +
                               value.entry +
                               "': a method subsection sweeps an entry of that name too; their "
                               "CSV columns would be one");
    });
    record_parameters();
    if (!run.run_points.empty())
      return run;
    // Every study checks its input before any of them runs (a study may read the parameters
    // the run uses).
    for (const auto& study : run.studies)
      try
      {
        if (run.domain.equation->prestressed() && !study.study->takes_prestress())
          throw InputError(
              "the study computes no spectrum, and " + std::string(prestress_entry) +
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
    throw InputError(filename + ": " + (point ? "run '" + point->label + "': " : std::string()) +
                     error.what());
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

const SelectionTable<ParallelConfigurations>& parallel_configurations_names()
{
  static const SelectionTable<ParallelConfigurations> names{
      {"auto", ParallelConfigurations::automatic},
      {"true", ParallelConfigurations::always},
      {"false", ParallelConfigurations::never}};
  return names;
}

template struct RunDescription<1>;
template struct RunDescription<2>;
template struct RunDescription<3>;
} // namespace sphfem

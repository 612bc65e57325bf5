#include <sphfem/core/input_error.h>
#include <sphfem/core/method_sweep.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/version.h>
#include <sphfem/driver/application.h>
#include <sphfem/output/csv_table.h>
#include <sphfem/output/interrupt.h>
#include <sphfem/output/output_directory.h>
#include <sphfem/output/run_record.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace sphfem
{
namespace
{
const char* const usage = R"(Usage:
  sphfem [--quiet] FILE.prm|FILE.json    run the studies the parameter file asks for
  sphfem [--quiet] FILE... (two or more) run each file in turn, in this one process, each
                                         with its own output; a file that fails is
                                         reported and the next one runs; the exit code
                                         is the worst of them
  sphfem --print-parameters[=prm|=json] [--dimension=1|2|3] [FILE]
                                         print every parameter with its documentation,
                                         default and allowed values for that dimension
                                         (default 1; with FILE: the values FILE sets, in
                                         its dimension), then exit
  sphfem --help                          this text
  sphfem --version                       version and git revision

Results go to the parameter file's 'Output directory': the studies' CSV files,
parameters.prm (the parameters used) and run.json (version, date, wall times).
Exit codes: 0 success, 1 computation failed, 2 bad input (nothing written).
)";

struct CommandLine
{
  bool help = false;
  bool version = false;
  bool quiet = false;
  bool print_parameters = false;
  bool json = false;
  unsigned int dimension = 1;
  /// The parameter files, run in this order.
  std::vector<std::string> files;
  /// The one being run.
  std::string file;
};

CommandLine parse_command_line(const std::vector<std::string>& arguments)
{
  CommandLine command_line;
  for (const auto& argument : arguments)
  {
    if (argument == "--help" || argument == "-h")
      command_line.help = true;
    else if (argument == "--version")
      command_line.version = true;
    else if (argument == "--quiet" || argument == "-q")
      command_line.quiet = true;
    else if (argument == "--print-parameters" || argument == "--print-parameters=prm")
      command_line.print_parameters = true;
    else if (argument == "--print-parameters=json")
      command_line.print_parameters = command_line.json = true;
    else if (argument == "--dimension=1" || argument == "--dimension=2" ||
             argument == "--dimension=3")
      command_line.dimension = argument.back() - '0';
    else if (argument.rfind("--dimension", 0) == 0)
      throw InputError("option '" + argument +
                       "': the dimension is 1, 2 or 3, as in "
                       "--dimension=2");
    else if (argument.rfind("-", 0) == 0)
      throw InputError("unknown option '" + argument + "'; see sphfem --help");
    else
      command_line.files.push_back(argument);
  }
  if (command_line.print_parameters && command_line.files.size() > 1)
    throw InputError("--print-parameters takes one parameter file, not '" + command_line.files[0] +
                     "' and '" + command_line.files[1] + "'");
  if (!command_line.help && !command_line.version && !command_line.print_parameters &&
      command_line.files.empty())
    throw InputError("no parameter file given; see sphfem --help");
  if (!command_line.files.empty())
    command_line.file = command_line.files.front();
  return command_line;
}

/// "configuration 'x' is not in Methods; ignored" for every switched-off configuration.
template <int dim>
std::vector<std::string> ignored_notices(const RunDescription<dim>& description)
{
  std::vector<std::string> notices;
  for (const auto& label : description.ignored_labels)
    notices.push_back("configuration '" + label + "' is not in Methods; ignored");
  return notices;
}

/// "configuration 'x' is skipped: <reason>" for every configuration of a sweep its checks
/// refused.
template <int dim>
std::vector<std::string> skipped_notices(const RunDescription<dim>& description)
{
  std::vector<std::string> notices;
  for (const auto& skipped : description.skipped)
    notices.push_back("configuration '" + skipped.label + "' is skipped: " + skipped.reason);
  return notices;
}

/// The CSV files with a column per swept entry after their 'method' column, holding each
/// configuration's value, so that a long-format table needs no parsing of labels. In a run of a
/// sweep outside the method subsections every CSV file has a column per entry of that sweep,
/// in front where the table names no configuration.
template <int dim>
void add_swept_columns(const RunDescription<dim>& description, std::vector<ResultFile>& files)
{
  if (description.swept_entries.empty() && !description.point)
    return;
  std::vector<std::string> columns;
  for (const auto& entry : description.swept_entries)
    columns.push_back(swept_column(entry));
  // A run of a sweep outside the method subsections: its values in every configuration's rows.
  std::vector<std::string> point_values;
  if (description.point)
    for (const auto& value : description.point->values)
    {
      columns.push_back(swept_column(value.entry));
      point_values.push_back(value.value);
    }
  std::map<std::string, std::vector<std::string>> values_of;
  std::set<std::string> swept_labels;
  for (const auto& configuration : description.methods)
  {
    values_of[configuration.label] = configuration.swept_entry_values;
    values_of[configuration.label].insert(values_of[configuration.label].end(),
                                          point_values.begin(), point_values.end());
    if (!configuration.swept.empty() || description.point)
      swept_labels.insert(configuration.label);
  }
  // A table that names no swept configuration (the stability map's rows name their label in
  // Methods beside the swept values) is left as it is.
  std::vector<std::string> point_columns(columns.end() - point_values.size(), columns.end());
  for (auto& file : files)
  {
    if (file.name.size() <= 4 || file.name.compare(file.name.size() - 4, 4, ".csv") != 0)
      continue;
    if (column_holds_any(file.content, "method", swept_labels))
      file.content = with_columns_after(file.content, "method", columns, values_of);
    else if (description.point)
      // Rows of no configuration (a map's, say) still tell which run they are of.
      file.content = with_leading_columns(file.content, point_columns, point_values);
  }
}

/// summary.md: the run, its method configurations, then each study's section with its plots.
template <int dim>
std::string summary_markdown(const RunDescription<dim>& description,
                             const RunRecord& record,
                             const std::vector<StudyOutput>& studies,
                             const std::vector<std::string>& names)
{
  std::ostringstream md;
  md << "# sphfem results: " << description.parameter_file << "\n\n"
     << "sphfem " << version << " (" << git_revision << "), started " << record.started << ". "
     << description.domain.description()
     << ". The parameters used are in [parameters.prm](parameters.prm).\n\n"
     << "| method | kind | discretisation |\n|---|---|---|\n";
  for (const auto& configuration : description.methods)
    md << "| " << configuration.label << " | " << configuration.kind << " | "
       << configuration.method->description(description.domain) << " |\n";
  for (const auto& notice : ignored_notices(description))
    md << "\nNote: " << notice << ".\n";
  if (!description.skipped.empty())
  {
    md << "\nSkipped (`Skip invalid combinations`):\n\n| configuration | reason |\n|---|---|\n";
    for (const auto& skipped : description.skipped)
      md << "| " << skipped.label << " | " << skipped.reason << " |\n";
  }
  for (const auto& study : studies)
  {
    md << "\n" << study.summary;
    for (const auto& plot : study.plots)
    {
      if (std::find(names.begin(), names.end(), plot + ".svg") != names.end())
        md << "\n![" << plot << "](" << plot << ".svg)\n";
      else
        md << "\n`" << plot << ".gp` was not rendered (is gnuplot installed?).\n";
    }
  }
  return md.str();
}

/// "a.prm, b.prm", or "none".
std::string listed(const std::vector<std::string>& files)
{
  std::string text;
  for (const auto& file : files)
    text += (text.empty() ? "" : ", ") + file;
  return text.empty() ? "none" : text;
}

/// The output directory of `description`, checked on rank 0 before anything runs; under MPI
/// the other ranks learn whether it is usable (and hold none).
template <int dim>
std::optional<OutputDirectory> checked_output(const RunDescription<dim>& description)
{
  std::optional<OutputDirectory> output;
  std::string refusal;
  if (parallel::is_root())
    try
    {
      output.emplace(description.parameter_file, description.output_directory,
                     description.overwrite, description.parameters_prm);
    }
    catch (const InputError& error)
    {
      refusal = error.what();
    }
  if (parallel::n_ranks() > 1)
    refusal = dealii::Utilities::MPI::broadcast(MPI_COMM_WORLD, refusal, 0);
  if (!refusal.empty())
    throw InputError(refusal);
  return output;
}

/// Every study of `description` on every configuration, the results written to `output`;
/// returns the CSV files written, as written (on rank 0; none on the others).
template <int dim>
std::vector<ResultFile> run_studies(const RunDescription<dim>& description,
                                    const std::optional<OutputDirectory>& output,
                                    RunLog& log,
                                    RunRecord& record)
{
  log.message(std::string("sphfem ") + version + " (" + git_revision +
              "): " + description.parameter_file +
              (description.point ? " [" + description.point->label + "]" : std::string()) + ", " +
              std::to_string(description.methods.size()) + " method configurations" +
              (description.skipped.empty()
                   ? std::string()
                   : " (" + std::to_string(description.skipped.size()) + " skipped)") +
              ", " +
              (dim == 1 ? "bar " + description.domain.boundary_description()
                        : description.domain.description()));
  for (const auto& notice : ignored_notices(description))
    log.message("notice: " + notice);
  for (const auto& notice : skipped_notices(description))
    log.message("notice: " + notice);

  std::vector<StudyOutput> studies;
  std::vector<ResultFile> files;
  std::vector<std::string> plots;
  for (const auto& configuration : description.studies)
  {
    studies.push_back(configuration.study->run(description, log));
    files.insert(files.end(), studies.back().files.begin(), studies.back().files.end());
    plots.insert(plots.end(), studies.back().plots.begin(), studies.back().plots.end());
  }
  add_swept_columns(description, files);
  files.push_back({"parameters.prm", description.parameters_prm});

  const auto finalize = [&](const std::vector<std::string>& names) {
    const std::string summary = summary_markdown(description, record, studies, names);
    record.wall_times = log.wall_times();
    record.files = names;
    record.files.push_back("summary.md");
    record.files.push_back(OutputDirectory::record_name);
    return std::vector<ResultFile>{{"summary.md", summary},
                                   {OutputDirectory::record_name, record.json()}};
  };
  if (!parallel::is_root())
    return {};
  output->write(files, plots, finalize, log);

  std::string written;
  for (const auto& name : record.files)
    written += (written.empty() ? "" : ", ") + name;
  log.message("wrote " + output->path() + ": " + written);
  std::vector<ResultFile> tables;
  for (const auto& file : files)
    if (std::filesystem::path(file.name).extension() == ".csv")
      tables.push_back(file);
  return tables;
}

/// The CSV files that every run of a sweep outside the method subsections wrote (`written`,
/// each run's): name -> one content per run.
std::map<std::string, std::vector<std::string>>
csv_files_of_every_run(const std::vector<std::vector<ResultFile>>& written)
{
  std::map<std::string, std::vector<std::string>> contents;
  for (const auto& of_run : written)
    for (const auto& file : of_run)
      contents[file.name].push_back(file.content);
  for (auto file = contents.begin(); file != contents.end();)
    file = file->second.size() == written.size() ? std::next(file) : contents.erase(file);
  return contents;
}

/// The runs of a sweep outside the method subsections: every point read and checked, and every
/// output directory, before the first runs; then each in its subdirectory, and in the output
/// directory a summary of the runs and each CSV file they all wrote with one header, joined.
template <int dim>
void run_points(const RunDescription<dim>& sweep,
                const CommandLine& command_line,
                RunLog& log,
                RunRecord& record,
                std::ostream& out,
                std::ostream& err)
{
  std::vector<RunDescription<dim>> points;
  {
    const auto timing = log.stage("read parameters of every run");
    for (const auto& point : sweep.run_points)
      points.push_back(RunDescription<dim>::from_file(sweep.parameter_file, &point));
  }
  const std::optional<OutputDirectory> output = checked_output(sweep);
  std::vector<std::optional<OutputDirectory>> outputs;
  for (const auto& point : points)
    outputs.push_back(checked_output(point));
  log.message(std::string("sphfem ") + version + " (" + git_revision +
              "): " + sweep.parameter_file + ", a sweep of " + std::to_string(points.size()) +
              " runs, each in " + sweep.output_directory + "/<its label>");

  std::vector<std::vector<ResultFile>> written;
  // An interrupt ends the process with the finished runs complete and the others absent.
  const std::string interrupted = interrupt::current_message();
  std::vector<std::string> labels;
  for (const auto& point : points)
    labels.push_back(point.point->label);
  for (std::size_t p = 0; p < points.size(); ++p)
  {
    interrupt::set_message(
        interrupted + " (in run '" + labels[p] +
        "' of a sweep: runs complete: " + listed({labels.begin(), labels.begin() + p}) +
        "; not run: " + listed({labels.begin() + p + 1, labels.end()}) + ")");
    log.message("run " + std::to_string(p + 1) + "/" + std::to_string(points.size()) + ": " +
                labels[p]);
    RunLog point_log(out, err, command_line.quiet);
    RunRecord point_record{command_line.file, RunRecord::now(), {}, {}};
    written.push_back(run_studies(points[p], outputs[p], point_log, point_record));
    for (const auto& [name, seconds] : point_log.wall_times())
      log.add_time(labels[p] + "/" + name, seconds);
  }
  interrupt::set_message(interrupted + " (every run of the sweep complete; " +
                         sweep.output_directory + "'s summary not written)");
  if (!parallel::is_root())
    return;

  // The columns of the swept entries are in every run's CSV files already: the files join.
  std::vector<ResultFile> files;
  std::vector<std::string> joined, not_joined;
  for (const auto& [name, contents] : csv_files_of_every_run(written))
  {
    const std::string header = contents.front().substr(0, contents.front().find('\n'));
    std::string all = header + "\n";
    bool one_header = true;
    for (const auto& content : contents)
    {
      const std::size_t end_of_header = content.find('\n');
      one_header = one_header && content.substr(0, end_of_header) == header;
      if (end_of_header != std::string::npos)
        all += content.substr(end_of_header + 1);
    }
    if (!one_header)
    {
      not_joined.push_back(name);
      continue;
    }
    files.push_back({name, all});
    joined.push_back(name);
  }
  files.push_back({"parameters.prm", sweep.parameters_prm});
  std::ostringstream md;
  md << "# sphfem results: " << sweep.parameter_file << "\n\n"
     << "sphfem " << version << " (" << git_revision << "), started " << record.started
     << ". A sweep of " << points.size()
     << " runs, each with its own results in its directory; the parameters of the file are in "
        "[parameters.prm](parameters.prm), those of each run in its own.\n\n| run |";
  for (const auto& value : points.front().point->values)
    md << " " << value.entry << " |";
  md << " summary |\n|---|";
  for (std::size_t v = 0; v < points.front().point->values.size(); ++v)
    md << "---|";
  md << "---|\n";
  for (const auto& point : points)
  {
    md << "| " << point.point->label << " |";
    for (const auto& value : point.point->values)
      md << " " << value.value << " |";
    md << " [summary.md](" << point.point->label << "/summary.md) |\n";
  }
  md << "\nThe CSV files every run wrote, their rows one after the other, each with a column per "
        "swept entry: ";
  for (std::size_t f = 0; f < joined.size(); ++f)
    md << (f ? ", " : "") << "[" << joined[f] << "](" << joined[f] << ")";
  if (joined.empty())
    md << "none";
  md << ".\n";
  if (!not_joined.empty())
  {
    md << "\nNot joined, their headers differing from run to run:";
    for (const auto& name : not_joined)
      md << " " << name;
    md << ".\n";
  }
  const auto finalize = [&](const std::vector<std::string>& names) {
    record.wall_times = log.wall_times();
    record.files = names;
    record.files.push_back("summary.md");
    record.files.push_back(OutputDirectory::record_name);
    return std::vector<ResultFile>{{"summary.md", md.str()},
                                   {OutputDirectory::record_name, record.json()}};
  };
  output->write(files, {}, finalize, log);
  log.message("wrote " + output->path() + ": summary.md, parameters.prm, run.json and " +
              std::to_string(joined.size()) + " joined CSV files");
}

template <int dim>
int run(const CommandLine& command_line, std::ostream& out, std::ostream& err)
{
  interrupt::install_handler();
  RunLog log(out, err, command_line.quiet);
  RunRecord record{command_line.file, RunRecord::now(), {}, {}};
  const RunDescription<dim> description = [&] {
    const auto timing = log.stage("read parameters");
    return RunDescription<dim>::from_file(command_line.file);
  }();
  if (!description.run_points.empty())
    run_points(description, command_line, log, record, out, err);
  else
    run_studies(description, checked_output(description), log, record);
  return 0;
}

/// What the command line asks for, below the one line where the dimension is chosen.
template <int dim>
int run_in(const CommandLine& command_line, std::ostream& out, std::ostream& err)
{
  if (command_line.print_parameters && command_line.file.empty())
    RunDescription<dim>::print_template(out, command_line.json);
  else if (command_line.print_parameters)
  {
    const RunDescription<dim> description = RunDescription<dim>::from_file(command_line.file);
    out << (command_line.json ? description.parameters_json : description.parameters_prm);
  }
  else
    return run<dim>(command_line, out, err);
  return 0;
}

/// One file of the command line (or none: help, version, the template), its errors caught:
/// the exit code, 0, 1 (a computation failed) or 2 (bad input). An interrupt propagates.
int run_one(const CommandLine& command_line, std::ostream& out, std::ostream& err)
{
  try
  {
    if (command_line.help)
      out << usage;
    else if (command_line.version)
      out << "sphfem " << version << " (" << git_revision << ")\n";
    else
    {
      const unsigned int dim =
          command_line.file.empty() ? command_line.dimension : read_dimension(command_line.file);
      return dim == 1   ? run_in<1>(command_line, out, err)
             : dim == 2 ? run_in<2>(command_line, out, err)
                        : run_in<3>(command_line, out, err);
    }
    return 0;
  }
  catch (const InputError& error)
  {
    err << "sphfem: error: " << error.what() << std::endl;
    return 2;
  }
  catch (const dealii::ExceptionBase& error)
  {
    err << "sphfem: failed: " << one_line(error) << std::endl;
    return 1;
  }
  catch (const std::exception& error)
  {
    err << "sphfem: failed: " << error.what() << std::endl;
    return 1;
  }
}
} // namespace

int run_application(int argc, char** argv, std::ostream& all_out, std::ostream& all_err)
{
  // Under MPI every rank computes and only rank 0 speaks.
  std::ostream silent(nullptr);
  std::ostream& out = parallel::is_root() ? all_out : silent;
  std::ostream& err = parallel::is_root() ? all_err : silent;
  CommandLine command_line;
  try
  {
    command_line = parse_command_line({argv + 1, argv + argc});
  }
  catch (const InputError& error)
  {
    err << "sphfem: error: " << error.what() << std::endl;
    return 2;
  }
  if (command_line.files.size() <= 1)
    try
    {
      return run_one(command_line, out, err);
    }
    catch (const Interrupted&)
    {
      err << interrupt::current_message() << std::endl;
      return 130;
    }

  // A batch: the files in order in this one process, each with its own output; a file's
  // failure is reported and the next one runs; the exit code is the worst of them.
  std::vector<std::string> complete, refused, failed;
  int worst = 0;
  for (std::size_t f = 0; f < command_line.files.size(); ++f)
  {
    command_line.file = command_line.files[f];
    const std::vector<std::string> rest(command_line.files.begin() + f + 1,
                                        command_line.files.end());
    const std::string interrupted = "sphfem: interrupted in " + command_line.file +
                                    ", nothing of it written; complete: " + listed(complete) +
                                    "; not run: " + listed(rest);
    interrupt::set_message(interrupted);
    int status = 0;
    try
    {
      status = run_one(command_line, out, err);
    }
    catch (const Interrupted&)
    {
      err << interrupt::current_message() << std::endl;
      return 130;
    }
    (status == 0 ? complete : status == 2 ? refused : failed).push_back(command_line.file);
    worst = std::max(worst, status);
  }
  out << "sphfem: " << command_line.files.size() << " files: " << complete.size() << " complete"
      << (refused.empty() ? "" : ", refused " + listed(refused))
      << (failed.empty() ? "" : ", failed " + listed(failed)) << std::endl;
  return worst;
}
} // namespace sphfem

#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/run_description.h>
#include <sphfem/core/run_log.h>
#include <sphfem/core/version.h>
#include <sphfem/driver/application.h>
#include <sphfem/output/output_directory.h>
#include <sphfem/output/run_record.h>

#include <deal.II/base/exceptions.h>

#include <ostream>
#include <string>
#include <vector>

namespace sphfem
{
namespace
{
const char* const usage = R"(Usage:
  sphfem [--quiet] FILE.prm|FILE.json    run the studies the parameter file asks for
  sphfem --print-parameters[=prm|=json] [FILE]
                                         print every parameter with its documentation,
                                         default and allowed values (with FILE: the values
                                         FILE sets), then exit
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
    else if (argument.rfind("-", 0) == 0)
      throw InputError("unknown option '" + argument + "'; see sphfem --help");
    else if (!command_line.file.empty())
      throw InputError("one parameter file at a time, not '" + command_line.file + "' and '" +
                       argument + "'");
    else
      command_line.file = argument;
  }
  if (!command_line.help && !command_line.version && !command_line.print_parameters &&
      command_line.file.empty())
    throw InputError("no parameter file given; see sphfem --help");
  return command_line;
}

void run(const CommandLine& command_line, std::ostream& out)
{
  const std::string started = RunRecord::now();
  RunLog log(out, command_line.quiet);
  const RunDescription description = [&] {
    const auto timing = log.stage("read parameters");
    return RunDescription::from_file(command_line.file);
  }();
  const OutputDirectory output(description);
  log.message(std::string("sphfem ") + version + " (" + git_revision + "): " + command_line.file +
              ", " + std::to_string(description.methods.size()) + " method configurations, bar " +
              description.bar.end_conditions());

  std::vector<ResultFile> files;
  for (const auto& configuration : description.studies)
    for (auto& file : configuration.study->run(description, log))
      files.push_back(std::move(file));
  files.push_back({"parameters.prm", description.parameters_prm});

  RunRecord record{command_line.file, started, log.wall_times(), {}};
  for (const auto& file : files)
    record.files.push_back(file.name);
  record.files.push_back(OutputDirectory::record_name);
  files.push_back({OutputDirectory::record_name, record.json()});

  output.write(files);
  std::string written;
  for (const auto& name : record.files)
    written += (written.empty() ? "" : ", ") + name;
  log.message("wrote " + output.path() + ": " + written);
}
} // namespace

int run_application(int argc, char** argv, std::ostream& out, std::ostream& err)
{
  try
  {
    const CommandLine command_line = parse_command_line({argv + 1, argv + argc});
    if (command_line.help)
      out << usage;
    else if (command_line.version)
      out << "sphfem " << version << " (" << git_revision << ")\n";
    else if (command_line.print_parameters && command_line.file.empty())
      RunDescription::print_template(out, command_line.json);
    else if (command_line.print_parameters)
    {
      const RunDescription description = RunDescription::from_file(command_line.file);
      out << (command_line.json ? description.parameters_json : description.parameters_prm);
    }
    else
      run(command_line, out);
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
} // namespace sphfem

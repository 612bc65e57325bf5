#include <sphfem/core/input_error.h>
#include <sphfem/core/run_log.h>
#include <sphfem/output/interrupt.h>
#include <sphfem/output/output_directory.h>
#include <sphfem/output/plot_renderer.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sphfem
{
namespace fs = std::filesystem;

namespace
{
std::string read_file(const fs::path& path)
{
  std::ifstream in(path);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

std::vector<std::string> files_listed_in(const fs::path& record)
{
  try
  {
    return nlohmann::json::parse(read_file(record)).at("files").get<std::vector<std::string>>();
  }
  catch (const nlohmann::json::exception&)
  {
    return {};
  }
}

bool is_writable_directory(const fs::path& path)
{
  return fs::is_directory(path) && access(path.c_str(), W_OK | X_OK) == 0;
}
} // namespace

OutputDirectory::OutputDirectory(const std::string& parameter_file,
                                 const std::string& directory,
                                 const bool overwrite,
                                 const std::string& parameters_prm)
  : parameter_file(parameter_file)
  , directory(directory)
  , overwrite(overwrite)
{
  const std::string entry = parameter_file + ": entry 'Output directory' = '" + directory + "'";
  const fs::path path(directory);
  std::error_code error;
  if (fs::exists(path, error))
  {
    if (!fs::is_directory(path))
      throw InputError(entry + " is a file, not a directory");
    if (!is_writable_directory(path))
      throw InputError(entry + " is not writable");
    const fs::path parameters = path / "parameters.prm";
    const fs::path record = path / record_name;
    if (fs::exists(parameters) || fs::exists(record))
    {
      holds_same_results = read_file(parameters) == parameters_prm;
      previous_files = files_listed_in(record);
      if (!holds_same_results && !overwrite)
        throw InputError(entry + " holds the results of a different parameter file (its "
                                 "parameters.prm differs from this run's); choose another "
                                 "directory or set 'Overwrite = true'");
    }
    return;
  }

  // The directory will be created: its nearest existing ancestor must be a writable directory.
  fs::path ancestor = fs::absolute(path).parent_path();
  while (!fs::exists(ancestor, error) && ancestor.has_parent_path() &&
         ancestor != ancestor.parent_path())
    ancestor = ancestor.parent_path();
  if (!fs::is_directory(ancestor))
    throw InputError(entry + " cannot be created: '" + ancestor.string() +
                     "' is a file, not a directory");
  if (!is_writable_directory(ancestor))
    throw InputError(entry + " cannot be created: '" + ancestor.string() + "' is not writable");
}

void OutputDirectory::write(const std::vector<ResultFile>& files,
                            const std::vector<std::string>& plots,
                            const Finalizer& finalize,
                            RunLog& log) const
{
  const fs::path path(directory);
  const bool existed = fs::exists(path);
  fs::create_directories(path);
  const fs::path staging = path / (".sphfem-staging-" + std::to_string(::getpid()));
  fs::remove_all(staging);
  fs::create_directory(staging);
  // Whatever happens before the results are published, the staging goes, and so does a
  // directory this run created.
  bool published = false;
  const auto clean_up = [&] {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    if (!existed && fs::is_empty(path, ignored))
      fs::remove(path, ignored);
  };
  const auto write_file = [&](const ResultFile& file) {
    std::ofstream out(staging / file.name, std::ios::binary);
    out << file.content;
    out.close();
    if (!out)
      throw std::runtime_error("cannot write '" + (staging / file.name).string() + "'");
  };

  try
  {
    interrupt::begin_staging();
    std::vector<std::string> names;
    for (const auto& file : files)
    {
      write_file(file);
      names.push_back(file.name);
    }
    if (!plots.empty() && !gnuplot_available())
      log.warning("gnuplot not found: the plots are not rendered; their scripts and data are in " +
                  directory);
    else
    {
      std::vector<std::string> scripts;
      for (const auto& script : plots)
        scripts.push_back(script + ".gp");
      const std::vector<std::string> problems = render_plots(staging.string(), scripts);
      for (std::size_t k = 0; k < plots.size(); ++k)
      {
        if (!problems[k].empty())
          log.warning("gnuplot could not render " + scripts[k] + ": " + problems[k]);
        for (const char* extension : {".svg", ".png"})
          if (fs::exists(staging / (plots[k] + extension)))
            names.push_back(plots[k] + extension);
      }
    }
    for (const auto& file : finalize(names))
    {
      write_file(file);
      names.push_back(file.name);
    }

    const interrupt::Deferred deferred;
    if (interrupt::end_staging())
      throw Interrupted();
    if (!holds_same_results && !overwrite)
      for (const auto& name : names)
        if (fs::exists(path / name))
          throw InputError(parameter_file + ": entry 'Output directory' = '" + directory +
                           "' already has a file '" + name +
                           "' that no sphfem run recorded; set 'Overwrite = true' to replace it");
    for (const auto& name : names)
      fs::rename(staging / name, path / name);
    published = true;
    for (const auto& stale : previous_files)
      if (std::find(names.begin(), names.end(), stale) == names.end() &&
          fs::path(stale).filename() == fs::path(stale))
        fs::remove(path / stale);
    clean_up();
  }
  catch (...)
  {
    interrupt::end_staging();
    if (!published)
      clean_up();
    throw;
  }
}
} // namespace sphfem

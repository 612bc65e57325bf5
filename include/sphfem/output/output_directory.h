#pragma once

#include <sphfem/core/result_file.h>

#include <functional>
#include <string>
#include <vector>

namespace sphfem
{
class RunLog;

/// Where a run's results go. The checks happen when it is constructed, before anything runs,
/// and create nothing: a run that fails leaves no file behind and changes none.
class OutputDirectory
{
public:
  /// The directory `directory` for the results of `parameter_file`, whose parameters as used
  /// are `parameters_prm`. Throws InputError if the directory cannot be created or written,
  /// or if it holds the results of a different parameter file and `overwrite` is false.
  OutputDirectory(const std::string& parameter_file,
                  const std::string& directory,
                  bool overwrite,
                  const std::string& parameters_prm);

  /// Builds the files that describe the whole run (summary.md, run.json) from the names of
  /// every other file, once the plots are rendered.
  using Finalizer = std::function<std::vector<ResultFile>(const std::vector<std::string>& names)>;

  /// Creates the directory and stages every file in a hidden subdirectory, renders the gnuplot
  /// scripts `plots` there (a warning if gnuplot is missing or fails), adds what `finalize`
  /// returns, and only then moves everything into place: a file is complete or absent, also
  /// after an interrupt (which throws Interrupted). When overwriting the results of a
  /// different parameter file, the files its run.json lists and this run does not write are
  /// removed, so that the directory describes one run only.
  void write(const std::vector<ResultFile>& files,
             const std::vector<std::string>& plots,
             const Finalizer& finalize,
             RunLog& log) const;

  const std::string& path() const { return directory; }

  /// The file, in every results directory, that lists the files of its run.
  static constexpr const char* record_name = "run.json";

private:
  std::string parameter_file;
  std::string directory;
  bool overwrite;
  /// The directory holds the results of this same parameter file (re-running is allowed).
  bool holds_same_results = false;
  /// Files listed by the run.json already there.
  std::vector<std::string> previous_files;
};
} // namespace sphfem

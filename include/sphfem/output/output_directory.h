#pragma once

#include <sphfem/core/study.h>

#include <string>
#include <vector>

namespace sphfem
{
struct RunDescription;

/// Where a run's results go. The checks happen when it is constructed, before anything runs,
/// and create nothing: a run that fails leaves no file behind and changes none.
class OutputDirectory
{
public:
  /// Throws InputError if the directory cannot be created or written, or if it holds the
  /// results of a different parameter file and Overwrite is false.
  explicit OutputDirectory(const RunDescription& run);

  /// Creates the directory and writes every file completely or not at all (temporary name,
  /// then rename), in order; the last one marks the run as complete. When overwriting the
  /// results of a different parameter file, the files its run.json lists and this run does
  /// not write are removed, so that the directory describes one run only.
  void write(const std::vector<ResultFile>& files) const;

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

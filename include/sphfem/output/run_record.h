#pragma once

#include <map>
#include <string>
#include <vector>

namespace sphfem
{
/// What run.json records about a run.
struct RunRecord
{
  std::string parameter_file;
  std::string started;                      ///< UTC, ISO 8601
  std::map<std::string, double> wall_times; ///< seconds per stage
  std::vector<std::string> files;           ///< every file the run wrote, run.json included

  /// The current UTC time, ISO 8601, to the second.
  static std::string now();

  /// run.json: sphfem version, git revision, start date, wall time per stage, the BLAS and
  /// LAPACK libraries in use, files.
  std::string json() const;

  /// The BLAS and LAPACK shared libraries loaded into this process (real paths).
  static std::vector<std::string> linear_algebra_libraries();

  /// OpenBLAS's own description of its build (threading, core), or empty without OpenBLAS.
  static std::string openblas_configuration();
};
} // namespace sphfem

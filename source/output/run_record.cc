#include <sphfem/core/version.h>
#include <sphfem/output/run_record.h>

#include <nlohmann/json.hpp>

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>

namespace sphfem
{
std::vector<std::string> RunRecord::linear_algebra_libraries()
{
  // The reference BLAS and LAPACK interfaces (libblas, liblapack) and the implementations
  // behind them (OpenBLAS, BLIS, ATLAS, MKL) loaded into this process, resolved through the
  // symbolic links that Debian's alternatives system sets.
  std::vector<std::string> libraries;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        const std::string name = info->dlpi_name ? info->dlpi_name : "";
        const std::string file = std::filesystem::path(name).filename().string();
        bool linear_algebra = false;
        for (const char* prefix :
             {"libblas", "liblapack", "libopenblas", "libblis", "libatlas", "libmkl"})
          linear_algebra = linear_algebra || file.rfind(prefix, 0) == 0;
        if (linear_algebra)
        {
          std::error_code error;
          const auto resolved = std::filesystem::canonical(name, error);
          static_cast<std::vector<std::string>*>(data)->push_back(error ? name : resolved.string());
        }
        return 0;
      },
      &libraries);
  std::sort(libraries.begin(), libraries.end());
  libraries.erase(std::unique(libraries.begin(), libraries.end()), libraries.end());
  return libraries;
}

std::string RunRecord::openblas_configuration()
{
  using Query = char* (*)();
  const auto query = reinterpret_cast<Query>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  return query ? query() : "";
}

std::string RunRecord::now()
{
  const std::time_t seconds =
      std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string RunRecord::json() const
{
  nlohmann::ordered_json record;
  record["sphfem_version"] = version;
  record["git_revision"] = git_revision;
  record["started"] = started;
  record["parameter_file"] = parameter_file;
  record["wall_time_seconds"] = wall_times;
  record["blas_lapack"] = linear_algebra_libraries();
  if (const std::string openblas = openblas_configuration(); !openblas.empty())
    record["openblas"] = openblas;
  record["files"] = files;
  return record.dump(2) + "\n";
}
} // namespace sphfem

#include <sphfem/core/version.h>
#include <sphfem/output/run_record.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <ctime>

namespace sphfem
{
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
  record["files"] = files;
  return record.dump(2) + "\n";
}
} // namespace sphfem

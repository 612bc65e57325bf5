#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace sphfem::testing
{
namespace fs = std::filesystem;

struct RunResult
{
  int exit_code;
  std::string out;
  std::string err;
};

inline std::string read_text(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream content;
  content << in.rdbuf();
  return content.str();
}

inline void write_text(const fs::path& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary) << text;
}

/// A fresh working directory per test, removed afterwards.
class RunTest : public ::testing::Test
{
protected:
  void SetUp() override
  {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : name)
      if (c == '/')
        c = '_';
    work = fs::temp_directory_path() / ("sphfem-run-tests-" + std::to_string(::getpid())) / name;
    fs::remove_all(work);
    fs::create_directories(work);
  }

  void TearDown() override
  {
    if (!HasFailure())
      fs::remove_all(work);
  }

  /// Runs the sphfem executable in the working directory.
  RunResult sphfem(const std::string& arguments) const
  {
    const std::string command = "cd '" + work.string() + "' && '" SPHFEM_EXECUTABLE "' " +
                                arguments + " > stdout.txt 2> stderr.txt";
    const int status = std::system(command.c_str());
    RunResult result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(work / "stdout.txt"),
                     read_text(work / "stderr.txt")};
    fs::remove(work / "stdout.txt");
    fs::remove(work / "stderr.txt");
    return result;
  }

  /// Runs parameter-files/NAME.prm of the source tree (with `options`, e.g. "-q") in the working
  /// directory, expects success and returns its output directory, output/NAME.
  fs::path run_parameter_file(const std::string& name,
                              const std::string& options = "-q",
                              RunResult* result_out = nullptr) const;

  /// Every file under the working directory, with its content.
  std::map<std::string, std::string> snapshot() const
  {
    std::map<std::string, std::string> files;
    for (const auto& entry : fs::recursive_directory_iterator(work))
      files[fs::relative(entry.path(), work).string()] =
          entry.is_regular_file() ? read_text(entry.path()) : "<directory>";
    return files;
  }

  fs::path work;
};

inline const fs::path source_dir = SPHFEM_SOURCE_DIR;

inline fs::path RunTest::run_parameter_file(const std::string& name,
                                            const std::string& options,
                                            RunResult* result_out) const
{
  const RunResult result =
      sphfem(options + " '" + (source_dir / "parameter-files" / (name + ".prm")).string() + "'");
  EXPECT_EQ(result.exit_code, 0) << result.err;
  if (result_out)
    *result_out = result;
  return work / "output" / name;
}

/// Plots are rendered only where gnuplot is installed (scripts/test installs it).
inline bool gnuplot_installed()
{
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

/// A CSV file as a header and rows of fields.
struct Csv
{
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;

  double number(const std::size_t row, const std::string& column) const
  {
    return std::stod(rows.at(row).at(column));
  }
};

/// The fields of a line, an empty last one included ("a,b," has three).
inline std::vector<std::string> split(const std::string& line, const char separator = ',')
{
  std::vector<std::string> fields(1);
  for (const char c : line)
    if (c == separator)
      fields.emplace_back();
    else
      fields.back() += c;
  return fields;
}

inline Csv read_csv(const fs::path& path)
{
  Csv csv;
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  csv.header = split(line);
  while (std::getline(in, line))
  {
    const auto fields = split(line);
    EXPECT_EQ(fields.size(), csv.header.size()) << path << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < fields.size() && i < csv.header.size(); ++i)
      row[csv.header[i]] = fields[i];
    csv.rows.push_back(row);
  }
  return csv;
}

/// Rows of `csv` whose columns have the given values.
inline std::vector<std::size_t> rows_where(const Csv& csv,
                                           const std::map<std::string, std::string>& values)
{
  std::vector<std::size_t> rows;
  for (std::size_t row = 0; row < csv.rows.size(); ++row)
  {
    bool all = true;
    for (const auto& [column, value] : values)
      all = all && csv.rows[row].at(column) == value;
    if (all)
      rows.push_back(row);
  }
  return rows;
}
} // namespace sphfem::testing

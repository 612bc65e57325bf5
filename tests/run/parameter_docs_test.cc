#include "run_helpers.h"

#include <cstdlib>
#include <sstream>

namespace sphfem::testing
{
namespace
{
using ParameterDocs = RunTest;

/// The first line (counted from 1) where `a` and `b` differ, with both versions of it.
std::string first_difference(const std::string& a, const std::string& b)
{
  std::istringstream in_a(a), in_b(b);
  std::string line_a, line_b;
  for (unsigned int line = 1;; ++line)
  {
    const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
    const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
    if (!more_a && !more_b)
      return "the files differ only in their last line's newline";
    if (more_a != more_b || line_a != line_b)
      return "line " + std::to_string(line) +
             ":\n  committed: " + (more_a ? line_a : "<end of file>") +
             "\n  generated: " + (more_b ? line_b : "<end of file>");
  }
}

// doc/parameters.md is what scripts/generate-parameter-docs makes of this sphfem's
// --print-parameters in 1D, 2D and 3D: an entry added, renamed or documented anew without
// regenerating the file fails here. Three listings, no computation.
TEST_F(ParameterDocs, CommittedFileIsTheGeneratedOne)
{
  const fs::path generated = work / "parameters.md";
  const std::string command = "'" + (source_dir / "scripts" / "generate-parameter-docs").string() +
                              "' '" SPHFEM_EXECUTABLE "' '" + generated.string() + "' > '" +
                              (work / "stdout.txt").string() + "' 2> '" +
                              (work / "stderr.txt").string() + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "scripts/generate-parameter-docs failed: " << read_text(work / "stderr.txt");
  EXPECT_TRUE(read_text(work / "stderr.txt").empty()) << read_text(work / "stderr.txt");

  const std::string committed = read_text(source_dir / "doc" / "parameters.md");
  const std::string current = read_text(generated);
  ASSERT_FALSE(current.empty());
  EXPECT_TRUE(committed == current)
      << "doc/parameters.md is not the current sphfem's --print-parameters; run "
         "scripts/generate-parameter-docs (or scripts/generate-parameter-docs path/to/sphfem) "
         "and commit doc/parameters.md. First difference at "
      << first_difference(committed, current);
}
} // namespace
} // namespace sphfem::testing

#include "run_helpers.h"

namespace sphfem::testing
{
namespace
{
using OutputDirectoryRun = RunTest;

std::string
parameter_file(const std::string& study, const unsigned int n_elements, const bool overwrite)
{
  return "set Output directory = results\n"
         "set Overwrite = " +
         std::string(overwrite ? "true" : "false") +
         "\n"
         "set Study = " +
         study +
         "\n"
         "set Methods = p1\n"
         "subsection Method p1\n  set Kind = fem\n  set Number of elements = " +
         std::to_string(n_elements) + "\nend\n";
}

TEST_F(OutputDirectoryRun, SameParameterFileMayRunAgain)
{
  write_text(work / "a.prm", parameter_file("spectrum", 10, false));
  ASSERT_EQ(sphfem("a.prm").exit_code, 0);
  const RunResult again = sphfem("a.prm");
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(OutputDirectoryRun, DifferentParameterFileIsRefusedUnlessOverwriteIsSet)
{
  write_text(work / "a.prm", parameter_file("spectrum, static", 10, false));
  ASSERT_EQ(sphfem("a.prm").exit_code, 0);
  ASSERT_TRUE(fs::exists(work / "results" / "static.csv"));

  write_text(work / "b.prm", parameter_file("spectrum", 20, false));
  const auto before = snapshot();
  const RunResult refused = sphfem("b.prm");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("b.prm: entry 'Output directory' = 'results' holds the results of a "
                             "different parameter file"),
            std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("Overwrite = true"), std::string::npos);
  EXPECT_EQ(snapshot(), before) << "nothing of the earlier run changed";

  write_text(work / "b.prm", parameter_file("spectrum", 20, true));
  const RunResult overwritten = sphfem("b.prm");
  EXPECT_EQ(overwritten.exit_code, 0) << overwritten.err;
  EXPECT_EQ(read_csv(work / "results" / "spectrum.csv").rows.size(), 19u);
  EXPECT_FALSE(fs::exists(work / "results" / "static.csv"))
      << "a file of the replaced run that this run does not write is removed";
}

TEST_F(OutputDirectoryRun, UnrecordedFileIsNotOverwritten)
{
  fs::create_directories(work / "results");
  write_text(work / "results" / "spectrum.csv", "the user's own file\n");
  write_text(work / "a.prm", parameter_file("spectrum", 10, false));
  const RunResult refused = sphfem("a.prm");
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("'spectrum.csv' that no sphfem run recorded"), std::string::npos)
      << refused.err;
  EXPECT_EQ(read_text(work / "results" / "spectrum.csv"), "the user's own file\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(work / "results"), fs::directory_iterator()), 1);
}

TEST_F(OutputDirectoryRun, MissingDirectoriesAreCreated)
{
  write_text(work / "a.prm", "set Output directory = deep/er/results\nset Methods = p1\n"
                             "subsection Method p1\n  set Kind = fem\nend\n");
  ASSERT_EQ(sphfem("a.prm").exit_code, 0);
  EXPECT_TRUE(fs::exists(work / "deep/er/results/spectrum.csv"));
  EXPECT_TRUE(fs::exists(work / "deep/er/results/parameters.prm"));
  EXPECT_TRUE(fs::exists(work / "deep/er/results/run.json"));
}
} // namespace
} // namespace sphfem::testing

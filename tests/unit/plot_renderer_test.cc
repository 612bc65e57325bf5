#include <sphfem/output/plot_renderer.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sphfem
{
namespace
{
namespace fs = std::filesystem;

class PlotRenderer : public ::testing::Test
{
protected:
  void SetUp() override
  {
    if (!gnuplot_available())
      GTEST_SKIP() << "gnuplot is not installed";
    root = fs::temp_directory_path() / ("sphfem-plot-renderer-" + std::to_string(::getpid()));
    fs::create_directories(root / "first");
    fs::create_directories(root / "second");
  }
  void TearDown() override { fs::remove_all(root); }

  void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

  fs::path root;
};

// The gnuplot processes outlive a call: the scripts of a second directory land there and not
// in the first one's, a script sees none of the variables an earlier one set, and an error
// is reported with gnuplot's message while the next script still draws.
TEST_F(PlotRenderer, EachScriptDrawsInItsDirectoryFromGnuplotsDefaults)
{
  const std::string draw = "set terminal pngcairo size 200,100\nset output 'curve.png'\n"
                           "plot x\n";
  write(root / "first" / "sets.gp", "leaked = 1\n" + draw);
  write(root / "first" / "fails.gp", "plot undefined_name\n");
  EXPECT_EQ(render_plots((root / "first").string(), {"sets.gp"}), std::vector<std::string>{""});
  EXPECT_TRUE(fs::exists(root / "first" / "curve.png"));
  EXPECT_GT(fs::file_size(root / "first" / "curve.png"), 0u);

  write(root / "second" / "checks.gp", "if (exists(\"leaked\")) plot undefined_name\n" + draw);
  write(root / "second" / "fails.gp", "plot undefined_name\n");
  write(root / "second" / "draws.gp",
        "set terminal pngcairo size 200,100\nset output 'other.png'\nplot x\n");
  fs::remove(root / "first" / "curve.png");
  const std::vector<std::string> problems =
      render_plots((root / "second").string(), {"checks.gp", "fails.gp", "draws.gp"});
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0], "");
  EXPECT_NE(problems[1].find("undefined"), std::string::npos) << problems[1];
  EXPECT_EQ(problems[2], "");
  EXPECT_TRUE(fs::exists(root / "second" / "curve.png"));
  EXPECT_TRUE(fs::exists(root / "second" / "other.png"));
  EXPECT_FALSE(fs::exists(root / "first" / "curve.png"));
}
} // namespace
} // namespace sphfem

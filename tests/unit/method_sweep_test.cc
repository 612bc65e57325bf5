#include <sphfem/core/input_error.h>
#include <sphfem/core/method_sweep.h>
#include <sphfem/output/csv_table.h>

#include <gtest/gtest.h>

#include <limits>
#include <set>

namespace sphfem
{
namespace
{
TEST(MethodSweep, ExpandsIntoTheProductInTheOrderOfNestedLoops)
{
  const auto sweep =
      parse_sweep(" Smoothing length ratio as h : 1.5, 2,3 ; Kernel: cubic-spline, wendland-c2;"
                  "Number of particles as N: 21");
  ASSERT_EQ(sweep.size(), 3u);
  EXPECT_EQ(sweep[0].entry, "Smoothing length ratio");
  EXPECT_EQ(sweep[0].short_name, "h");
  EXPECT_EQ(sweep[0].values, (std::vector<std::string>{"1.5", "2", "3"}));
  EXPECT_EQ(sweep[1].short_name, "kernel");
  EXPECT_EQ(sweep_size(sweep), 6u);

  const auto points = expand_sweep("proj", sweep);
  ASSERT_EQ(points.size(), 6u);
  EXPECT_EQ(points[0].label, "proj[h=1.5;kernel=cubic-spline;N=21]");
  EXPECT_EQ(points[1].label, "proj[h=1.5;kernel=wendland-c2;N=21]");
  EXPECT_EQ(points[5].label, "proj[h=3;kernel=wendland-c2;N=21]");
  std::set<std::string> labels;
  for (const auto& point : points)
  {
    labels.insert(point.label);
    ASSERT_EQ(point.values.size(), 3u);
    EXPECT_EQ(point.values[2], (std::pair<std::string, std::string>{"Number of particles", "21"}));
  }
  EXPECT_EQ(labels.size(), 6u);
  EXPECT_EQ(points[4].values[0].second, "3");
  EXPECT_EQ(points[4].values[1].second, "cubic-spline");
}

TEST(MethodSweep, NoSweepIsOneConfigurationWithItsOwnLabel)
{
  const auto sweep = parse_sweep("  ");
  EXPECT_TRUE(sweep.empty());
  const auto points = expand_sweep("fe", sweep);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].label, "fe");
  EXPECT_TRUE(points[0].values.empty());
}

TEST(MethodSweep, DefaultNamesInLabelsAndColumns)
{
  const auto sweep = parse_sweep("Number of particles: 11");
  EXPECT_EQ(sweep[0].short_name, "number-of-particles");
  EXPECT_EQ(swept_column("Number of particles"), "number_of_particles");
}

TEST(MethodSweep, SizeSaturatesInsteadOfWrapping)
{
  std::string text;
  for (int e = 0; e < 30; ++e)
  {
    text += (e ? "; E" : "E") + std::to_string(e) + ":";
    for (int v = 0; v < 10; ++v)
      text += (v ? ", " : " ") + std::to_string(v);
  }
  EXPECT_EQ(sweep_size(parse_sweep(text)), std::numeric_limits<std::size_t>::max());
}

TEST(MethodSweep, RefusesWhatWouldMakeLabelsCollideOrUnreadable)
{
  const auto refused = [](const std::string& text, const std::string& fragment) {
    try
    {
      parse_sweep(text);
      ADD_FAILURE() << "accepted '" << text << "'";
    }
    catch (const InputError& error)
    {
      EXPECT_NE(std::string(error.what()).find(fragment), std::string::npos)
          << "'" << text << "': " << error.what();
    }
  };
  refused("Kernel cubic-spline", "has no ':'");
  refused(": 1, 2", "names no entry");
  refused("Kernel:", "the list of values is empty");
  refused("Kernel: a,, b", "an empty value");
  refused("Kernel: a, a", "is listed twice");
  refused("Kernel: a; Kernel: b", "is swept twice");
  refused("Kernel as k: a; Number of particles as k: 1", "is that of another swept entry");
  refused("Kernel as k/2: a", "may use letters");
  refused("Kind: fem, mfpm", "cannot be swept");
  refused("Kernel: a[1]", "holds a character");
}

TEST(SweptColumns, InsertedAfterTheKeyWithEachRowsValues)
{
  const std::string csv = "run,method,n,kernel\n1,a,1,x\n2,b,2,y\n3,reference,3,z\n";
  const std::string expected = "run,method,h,method_kernel,n,kernel\n1,a,1.5,c,1,x\n2,b,2,w,2,y\n"
                               "3,reference,,,3,z\n";
  EXPECT_EQ(
      with_columns_after(csv, "method", {"h", "kernel"}, {{"a", {"1.5", "c"}}, {"b", {"2", "w"}}}),
      expected);
  EXPECT_EQ(with_columns_after("mode,x\n1,0\n", "method", {"h"}, {}), "mode,x\n1,0\n");
  EXPECT_EQ(with_columns_after(csv, "method", {}, {}), csv);
}

// Blank lines separate the blocks gnuplot reads by index: they stay blank, and the values
// still follow their rows' keys.
TEST(SweptColumns, BlankLinesBetweenBlocksStayBlank)
{
  const std::string csv = "t,method\n0,a\n\n\n0,b\n\n";
  EXPECT_EQ(with_columns_after(csv, "method", {"h"}, {{"a", {"1"}}, {"b", {"2"}}}),
            "t,method,h\n0,a,1\n\n\n0,b,2\n\n");
  EXPECT_EQ(with_leading_columns(csv, {"E"}, {"3"}), "E,t,method\n3,0,a\n\n\n3,0,b\n\n");
}
} // namespace
} // namespace sphfem

#include "run_helpers.h"

#include <nlohmann/json.hpp>

#include <regex>

namespace sphfem::testing
{
namespace
{
using CommandLine = RunTest;

TEST_F(CommandLine, HelpDescribesUsageAndExitsZero)
{
  const RunResult result = sphfem("--help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("Usage:"), std::string::npos);
  EXPECT_NE(result.out.find("--print-parameters"), std::string::npos);
  EXPECT_TRUE(result.err.empty());
}

TEST_F(CommandLine, WithoutArgumentsOrWithUnknownOptionFails)
{
  for (const std::string arguments : {"", "--frobnicate"})
  {
    const RunResult result = sphfem(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments;
    EXPECT_EQ(result.err.rfind("sphfem: error: ", 0), 0u) << result.err;
    EXPECT_EQ(std::count(result.err.begin(), result.err.end(), '\n'), 1) << result.err;
  }
}

TEST_F(CommandLine, PrintedParametersDocumentEveryEntryAndRunAsTheyAre)
{
  const RunResult printed = sphfem("--print-parameters");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  for (const std::string entry : {"set Output directory",
                                  "set Overwrite",
                                  "set Study",
                                  "set Methods",
                                  "subsection Bar",
                                  "set Length",
                                  "set Axial stiffness",
                                  "set Linear density",
                                  "set Left end",
                                  "set Right end",
                                  "subsection Static problem",
                                  "set Load",
                                  "set Exact solution",
                                  "set Left condition",
                                  "set Right value",
                                  "subsection Method fem",
                                  "set Kind",
                                  "set Degree",
                                  "set Mass matrix",
                                  "set Number of elements",
                                  "set Node perturbation",
                                  "set Random seed"})
    EXPECT_NE(printed.out.find(entry), std::string::npos) << entry;
  // Documentation, defaults and allowed values are there too.
  EXPECT_NE(printed.out.find("# Polynomial degree p of FE_Q(p)"), std::string::npos);
  EXPECT_NE(printed.out.find("# Allowed: An integer n such that 1 <= n <= 8."), std::string::npos);
  EXPECT_NE(printed.out.find("# Allowed: Any one of consistent, lumped, spectral-element."),
            std::string::npos);

  // The listing is itself a parameter file.
  write_text(work / "template.prm", printed.out);
  const RunResult run = sphfem("--quiet template.prm");
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(run.out.empty()) << "--quiet prints nothing: " << run.out;
  EXPECT_TRUE(fs::exists(work / "output" / "spectrum.csv"));
}

TEST_F(CommandLine, PrintedJsonParametersAreValidJson)
{
  const RunResult printed = sphfem("--print-parameters=json");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  const auto parameters = nlohmann::json::parse(printed.out);
  EXPECT_EQ(parameters["Bar"]["Length"]["value"], "1");
  EXPECT_EQ(parameters["Method fem"]["Kind"]["value"], "fem");
  EXPECT_FALSE(parameters["Method fem"]["Degree"]["documentation"].get<std::string>().empty());
}

TEST_F(CommandLine, PrintParametersOfAFileShowsItsValues)
{
  const RunResult printed = sphfem("--print-parameters '" +
                                   (source_dir / "parameter-files/fem-spectra.prm").string() + "'");
  ASSERT_EQ(printed.exit_code, 0) << printed.err;
  EXPECT_NE(printed.out.find("subsection Method fem-p3"), std::string::npos);
  EXPECT_TRUE(std::regex_search(printed.out, std::regex("set Number of elements *= 100")));
  EXPECT_FALSE(fs::exists(work / "output")) << "printing parameters writes nothing";
}
} // namespace
} // namespace sphfem::testing

#include <sphfem/core/domain.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>

#include <deal.II/base/function.h>

#include <gtest/gtest.h>

#include <iostream>
#include <thread>
#include <vector>

namespace sphfem
{
namespace
{
// Parsing silences std::cerr for a moment (muparser's diagnosis goes there). Studies parse in
// the threads of configurations computed side by side: std::cerr must be the same stream
// afterwards, and every bad expression still one line of bad input.
TEST(Expression, ParsingInSeveralThreadsLeavesStandardErrorAsItWas)
{
  const Domain<2> square;
  std::streambuf* const before = std::cerr.rdbuf();
  std::vector<unsigned int> refused(2, 0);
  std::vector<std::thread> threads;
  for (unsigned int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      for (unsigned int k = 0; k < 200; ++k)
        try
        {
          parse_expression<2>(k % 2 ? "sin(pi*x)*y" : "sin(pi*x", square, "Function");
        }
        catch (const InputError& error)
        {
          if (std::string(error.what()).find('\n') == std::string::npos)
            ++refused[t];
        }
    });
  for (auto& thread : threads)
    thread.join();
  EXPECT_EQ(std::cerr.rdbuf(), before);
  EXPECT_EQ(refused[0], 100u);
  EXPECT_EQ(refused[1], 100u);
}
} // namespace
} // namespace sphfem

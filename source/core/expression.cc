#include <sphfem/core/bar.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace sphfem
{
namespace
{
/// Keeps std::cerr quiet while it lives: deal.II's FunctionParser prints muparser's diagnosis
/// there before throwing, and the user is to get one line.
class QuietStandardError
{
public:
  QuietStandardError()
    : saved(std::cerr.rdbuf(discarded.rdbuf()))
  {
  }
  ~QuietStandardError() { std::cerr.rdbuf(saved); }

private:
  std::ostringstream discarded;
  std::streambuf* saved;
};

} // namespace

std::unique_ptr<dealii::Function<1, double>>
parse_expression(const std::string& expression, const Bar& bar, const std::string& entry)

{
  const std::map<std::string, double> constants = {{"pi", dealii::numbers::PI},
                                                   {"L", bar.length},
                                                   {"EA", bar.axial_stiffness},
                                                   {"rho", bar.linear_density}};
  auto function = std::make_unique<dealii::FunctionParser<1>>();
  std::string problem;
  try
  {
    const QuietStandardError quiet;
    function->initialize("x", expression, constants);
    // muparser reports some mistakes (an unknown name, a missing operand) only on evaluation.
    const double value = function->value(dealii::Point<1>(0.5 * bar.length));
    if (!std::isfinite(value))
      problem = "evaluates to " + std::to_string(value) + " at x = L/2";
  }
  catch (const dealii::ExceptionBase& error)
  {
    // deal.II's ExcParseError reads "Parsing Error at Column <code>. The parser said: ...".
    problem = one_line(error);
    const std::string said = "The parser said: ";
    if (problem.find(said) != std::string::npos)
      problem = problem.substr(problem.find(said) + said.size());
  }
  if (!problem.empty())
    throw InputError("entry '" + entry + "' = '" + expression +
                     "' is not a function of x (allowed: muparser syntax with x, pi, L, EA, "
                     "rho): " +
                     problem);
  return function;
}

void check_derivative(const dealii::Function<1, double>& f,
                      const dealii::Function<1, double>& derivative,
                      const Bar& bar,
                      const std::string& f_entry,
                      const std::string& derivative_entry)
{
  const double step = 1e-3 * bar.length;
  for (unsigned int k = 0; k <= 10; ++k)
  {
    const double x = k * bar.length / 10;
    const auto at = [&](const double offset) { return f.value(dealii::Point<1>(x + offset)); };
    const double difference =
        (8 * (at(step) - at(-step)) - (at(2 * step) - at(-2 * step))) / (12 * step);
    const double given = derivative.value(dealii::Point<1>(x));
    if (std::abs(given - difference) > 1e-6 * (1 + std::abs(difference)))
    {
      std::ostringstream message;
      message << "entry '" << derivative_entry << "' is not the derivative of '" << f_entry
              << "': at x = " << x << " it is " << given << ", the derivative is " << difference;
      throw InputError(message.str());
    }
  }
}
} // namespace sphfem

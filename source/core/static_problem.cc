#include <sphfem/core/bar.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/one_line_message.h>
#include <sphfem/core/static_problem.h>

#include <deal.II/base/function_parser.h>
#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace sphfem
{
namespace
{
BoundaryKind boundary_kind(const std::string& name)
{
  return name == "dirichlet" ? BoundaryKind::dirichlet : BoundaryKind::neumann;
}

std::string to_string(const BoundaryKind kind)
{
  return kind == BoundaryKind::dirichlet ? "dirichlet" : "neumann";
}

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

/// Parses `expression` as a function of x with the bar's constants; `entry` names it in errors.
std::unique_ptr<dealii::FunctionParser<1>>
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
} // namespace

std::string StaticProblem::case_name() const
{
  return to_string(left.kind) + "-" + to_string(right.kind);
}

std::unique_ptr<dealii::Function<1, double>> StaticProblem::make_load(const Bar& bar) const
{
  return parse_expression(load, bar, "Static problem/Load");
}

std::unique_ptr<dealii::Function<1, double>>
StaticProblem::make_exact_solution(const Bar& bar) const
{
  return parse_expression(exact_solution, bar, "Static problem/Exact solution");
}

void StaticProblem::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Static problem");
  declare_entry(prm, "Load", "sin(pi*x)", dealii::Patterns::Anything(),
                "Distributed axial load f(x) of -EA u'' = f, in muparser syntax; it may use "
                "x, pi, L (the bar length), EA and rho.");
  declare_entry(prm, "Exact solution", "sin(pi*x)/pi^2", dealii::Patterns::Anything(),
                "Exact displacement u(x), against which errors are measured; same syntax.");
  const char* condition_documentation =
      "dirichlet prescribes the displacement u at this end; neumann prescribes the strain u' "
      "(EA u' is the end force). At least one end must be dirichlet.";
  for (const char* end : {"Left", "Right"})
  {
    declare_entry(prm, std::string(end) + " condition", "dirichlet",
                  dealii::Patterns::Selection("dirichlet|neumann"), condition_documentation);
    declare_entry(prm, std::string(end) + " value", "0", dealii::Patterns::Anything(),
                  "The prescribed u (dirichlet) or u' (neumann) at this end: a number or an "
                  "expression of pi, L, EA and rho, such as -1/pi.");
  }
  prm.leave_subsection();
}

StaticProblem StaticProblem::from_parameters(dealii::ParameterHandler& prm, const Bar& bar)
{
  StaticProblem problem;
  prm.enter_subsection("Static problem");
  problem.load = prm.get("Load");
  problem.exact_solution = prm.get("Exact solution");
  const auto end_value = [&](const std::string& end, const double x) {
    return parse_expression(prm.get(end + " value"), bar, "Static problem/" + end + " value")
        ->value(dealii::Point<1>(x));
  };
  problem.left = {boundary_kind(prm.get("Left condition")), end_value("Left", 0.0)};
  problem.right = {boundary_kind(prm.get("Right condition")), end_value("Right", bar.length)};
  prm.leave_subsection();

  if (problem.left.kind == BoundaryKind::neumann && problem.right.kind == BoundaryKind::neumann)
    throw InputError("entries 'Static problem/Left condition' and 'Static problem/Right "
                     "condition' are both neumann: the solution is then not unique (any "
                     "constant may be added); set at least one end to dirichlet");
  problem.make_load(bar);
  problem.make_exact_solution(bar);
  return problem;
}
} // namespace sphfem

#include <sphfem/core/bar.h>
#include <sphfem/core/expression.h>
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

std::unique_ptr<dealii::Function<1, double>>
StaticProblem::make_exact_derivative(const Bar& bar) const
{
  return parse_expression(exact_derivative, bar, "Static problem/Exact derivative");
}

StaticProblem StaticProblem::with_case(const BoundaryKind left_kind,
                                       const BoundaryKind right_kind,
                                       const Bar& bar) const
{
  const auto u = make_exact_solution(bar);
  const auto du = make_exact_derivative(bar);
  if (left_kind == BoundaryKind::neumann || right_kind == BoundaryKind::neumann)
    check_derivative(*u, *du, bar, "Static problem/Exact solution",
                     "Static problem/Exact derivative");
  const auto datum = [&](const BoundaryKind kind, const double x) {
    const dealii::Point<1> end(x);
    return BoundaryDatum{kind, kind == BoundaryKind::dirichlet ? u->value(end) : du->value(end)};
  };
  StaticProblem problem = *this;
  problem.left = datum(left_kind, 0.0);
  problem.right = datum(right_kind, bar.length);
  return problem;
}

void StaticProblem::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Static problem");
  declare_entry(prm, "Load", "sin(pi*x)", dealii::Patterns::Anything(),
                "Distributed axial load f(x) of -EA u'' = f, in muparser syntax; it may use "
                "x, pi, L (the bar length), EA and rho.");
  declare_entry(prm, "Exact solution", "sin(pi*x)/pi^2", dealii::Patterns::Anything(),
                "Exact displacement u(x), against which errors are measured; same syntax.");
  declare_entry(prm, "Exact derivative", "cos(pi*x)/pi", dealii::Patterns::Anything(),
                "u'(x), the derivative of the exact solution (checked against it): the convergence "
                "study takes its neumann data from it.");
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
  problem.exact_derivative = prm.get("Exact derivative");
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
  problem.make_exact_derivative(bar);
  return problem;
}
} // namespace sphfem

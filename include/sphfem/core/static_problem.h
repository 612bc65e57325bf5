#pragma once

#include <memory>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
template <int dim, typename Number>
class Function;
} // namespace dealii

namespace sphfem
{
struct Bar;

/// Which quantity is prescribed at one end of the static problem.
enum class BoundaryKind
{
  dirichlet, ///< u = value
  neumann    ///< u' = value (the strain, so that EA u' is the end force)
};

struct BoundaryDatum
{
  BoundaryKind kind = BoundaryKind::dirichlet;
  double value = 0.0;
};

/// -EA u'' = f on [0, L] with a condition at each end, f and the exact solution given as
/// expressions in x (seed eqs. 3.8-3.9 by default: f = sin(pi x), u = sin(pi x) / pi^2).
struct StaticProblem
{
  std::string load = "sin(pi*x)";
  std::string exact_solution = "sin(pi*x)/pi^2";
  std::string exact_derivative = "cos(pi*x)/pi";
  BoundaryDatum left;
  BoundaryDatum right;

  /// "dirichlet-dirichlet", "dirichlet-neumann", ...
  std::string case_name() const;

  /// f(x) and u(x) as deal.II functions; the expressions may use x, pi, L, EA and rho.
  std::unique_ptr<dealii::Function<1, double>> make_load(const Bar& bar) const;
  std::unique_ptr<dealii::Function<1, double>> make_exact_solution(const Bar& bar) const;
  std::unique_ptr<dealii::Function<1, double>> make_exact_derivative(const Bar& bar) const;

  /// The same load and exact solution with other end conditions, their values taken from the
  /// exact solution (dirichlet) or its derivative (neumann, which must then be the derivative
  /// of the exact solution: InputError otherwise).
  StaticProblem with_case(BoundaryKind left, BoundaryKind right, const Bar& bar) const;

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Throws InputError for an expression that does not parse or a problem without a
  /// Dirichlet end, whose solution is not unique.
  static StaticProblem from_parameters(dealii::ParameterHandler& prm, const Bar& bar);
};

/// A method's solution of a StaticProblem and its error against the exact solution.
struct StaticSolution
{
  std::vector<double> coordinates; ///< of the nodes or particles
  std::vector<double> values;      ///< u at those points
  unsigned int n_unknowns = 0;     ///< nodes or particles, boundary ones included
  double spacing = 0.0;            ///< element length or particle spacing
  double error_max = 0.0;          ///< max over the nodes or particles of |u_h - u|
  double error_l2 = 0.0;           ///< L2 norm of u_h - u
};
} // namespace sphfem

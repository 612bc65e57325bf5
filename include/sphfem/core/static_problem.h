#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <limits>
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
template <int dim>
class Domain;
template <int dim>
class FieldOutput;

/// Which quantity a part of the boundary prescribes in the static problem.
enum class BoundaryKind
{
  dirichlet, ///< u
  neumann,   ///< the traction: T du/dn of a scalar field (in 1D u' is the strain), sigma . n
  roller     ///< elasticity: the normal component u . n and the tangential traction
};

struct BoundaryDatum
{
  BoundaryKind kind = BoundaryKind::dirichlet;
  /// 1D: the prescribed u or u'. In 2D and 3D the data come from the exact solution and its
  /// gradient, and this is unused.
  double value = 0.0;
};

/// -div sigma(grad u) = f on the domain: -T lap u = f for the wave equation (-EA u'' = f on the
/// bar), -div sigma = f, f the body force, for elasticity; with a condition on each part of
/// the boundary; f, the exact solution and its gradient given as expressions (one per
/// component, separated by ';'). 1D default: the seed's eqs. 3.8-3.9, f = sin(pi x),
/// u = sin(pi x) / pi^2 (with EA = 1); for elasticity every component sin(pi x) sin(pi y)
/// (sin(pi z)) with its body force.
template <int dim>
struct StaticProblem
{
  /// The defaults for a field of `n_components` components.
  explicit StaticProblem(unsigned int n_components = 1);

  /// The components of the field: of the load and the solution (the gradient has dim times
  /// as many, du_a/dx_j at a dim + j).
  unsigned int n_components = 1;
  std::string load;
  std::string exact_solution;
  /// u' in 1D; in 2D and 3D the gradient, its components separated by ';'.
  std::string exact_gradient;
  /// One per boundary part of the domain.
  std::vector<BoundaryDatum> boundary;

  /// "dirichlet-neumann" and the like in 1D (left-right); otherwise "dirichlet" if every part
  /// is dirichlet, "mixed" if not.
  std::string case_name() const;

  /// f, u and grad u as deal.II functions of the domain's expression constants
  /// (n_components, n_components and dim n_components components).
  std::unique_ptr<dealii::Function<dim, double>> make_load(const Domain<dim>& domain) const;
  std::unique_ptr<dealii::Function<dim, double>>
  make_exact_solution(const Domain<dim>& domain) const;
  std::unique_ptr<dealii::Function<dim, double>>
  make_exact_gradient(const Domain<dim>& domain) const;

  /// The same problem with another case: 1D "dirichlet-dirichlet", "dirichlet-neumann",
  /// "neumann-dirichlet", end values taken from the exact solution (dirichlet) or its
  /// derivative (neumann, which must then be the derivative of the exact solution: InputError
  /// otherwise); in 2D and 3D "dirichlet" (every part) or "mixed" (this problem's own
  /// conditions).
  StaticProblem with_case(const std::string& case_name, const Domain<dim>& domain) const;

  /// The case names with_case() takes, "a|b|c".
  static std::string case_names();

  static void declare_parameters(dealii::ParameterHandler& prm);
  /// Throws InputError for an expression that does not parse or has the wrong number of
  /// components, a gradient or (elasticity) a load that does not belong to the exact
  /// solution, or boundary conditions that leave rigid-body motions, whose solution is not
  /// unique.
  static StaticProblem from_parameters(dealii::ParameterHandler& prm, const Domain<dim>& domain);

  /// For a displacement, InputError for a traction on a face the domain fixes, a roller on a
  /// curved part, or conditions that leave rigid-body motions: what a study that solves the
  /// static problem checks (a spectrum of a free body needs none of it).
  void check(const Domain<dim>& domain) const;

private:
  void check_elastic_boundary(const Domain<dim>& domain) const;
};

/// Errors of a discrete solution against the exact one, one definition of each norm.
namespace error_norms
{
/// max_i |u_i - u(x_i)| over the nodes or particles.
template <int dim>
double nodal_max(const std::vector<dealii::Point<dim>>& points,
                 const std::vector<double>& values,
                 const dealii::Function<dim, double>& exact);

/// The same over unknowns that are components of a vector field, u_i the component
/// components[i] at points[i] (components empty: a scalar field).
template <int dim>
double nodal_max(const std::vector<dealii::Point<dim>>& points,
                 const std::vector<unsigned int>& components,
                 const std::vector<double>& values,
                 const dealii::Function<dim, double>& exact);

/// sqrt(sum_i w_i (u_i - u(x_i))^2), the discrete L2 norm with weights (particle volumes).
template <int dim>
double weighted_l2(const std::vector<dealii::Point<dim>>& points,
                   const std::vector<double>& values,
                   const std::vector<double>& weights,
                   const dealii::Function<dim, double>& exact);
} // namespace error_norms

/// A method's solution of a StaticProblem and its errors against the exact solution.
template <int dim>
struct StaticSolution
{
  std::vector<dealii::Point<dim>> coordinates; ///< of the nodes or particles
  /// The component of each value (empty: a scalar field).
  std::vector<unsigned int> components;
  std::vector<double> values;  ///< u at those points
  unsigned int n_unknowns = 0; ///< nodes or particles, boundary ones included
  double spacing = 0.0;        ///< element length or particle spacing
  double error_max = 0.0;      ///< error_norms::nodal_max
  /// The L2 norm of u_h - u: integrated over the elements, or error_norms::weighted_l2 with
  /// the particle volumes.
  double error_l2 = 0.0;
  /// The H1 seminorm of u_h - u over the elements; NaN where a method has none.
  double error_h1 = std::numeric_limits<double>::quiet_NaN();
  /// Writes fields at `coordinates` (the solution, its error) for ParaView; null if none.
  std::shared_ptr<const FieldOutput<dim>> field_output;
};
} // namespace sphfem

#include <sphfem/core/boundary_parts.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/expression.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/static_problem.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <cmath>

namespace sphfem
{
namespace
{
const SelectionTable<BoundaryKind>& boundary_kind_names()
{
  static const SelectionTable<BoundaryKind> names{{"dirichlet", BoundaryKind::dirichlet},
                                                  {"neumann", BoundaryKind::neumann},
                                                  {"roller", BoundaryKind::roller}};
  return names;
}

/// The defaults: the seed's problem in 1D; u = prod_i sin(pi x_i) on the unit square or cube.
template <int dim>
struct Defaults
{
  static std::string load()
  {
    return dim == 1   ? "sin(pi*x)"
           : dim == 2 ? "2*pi^2*T*sin(pi*x)*sin(pi*y)"
                      : "3*pi^2*T*sin(pi*x)*sin(pi*y)*sin(pi*z)";
  }
  static std::string exact_solution()
  {
    return dim == 1   ? "sin(pi*x)/pi^2"
           : dim == 2 ? "sin(pi*x)*sin(pi*y)"
                      : "sin(pi*x)*sin(pi*y)*sin(pi*z)";
  }
  static std::string exact_gradient()
  {
    return dim == 1   ? "cos(pi*x)/pi"
           : dim == 2 ? "pi*cos(pi*x)*sin(pi*y); pi*sin(pi*x)*cos(pi*y)"
                      : "pi*cos(pi*x)*sin(pi*y)*sin(pi*z); pi*sin(pi*x)*cos(pi*y)*sin(pi*z); "
                        "pi*sin(pi*x)*sin(pi*y)*cos(pi*z)";
  }
};

/// The defaults of elasticity: every component u_a = phi = prod_i sin(pi x_i), whose body
/// force is f_a = -(mu lap phi + (lambda + mu) d_a div u) = d mu pi^2 phi + (lambda + mu)
/// (pi^2 phi - sum_(b != a) d_a d_b phi).
template <int dim>
struct ElasticDefaults
{
  static std::string phi() { return Defaults<dim>::exact_solution(); }

  /// d_a d_b phi for a != b.
  static std::string mixed(const unsigned int a, const unsigned int b)
  {
    const char* const x[] = {"x", "y", "z"};
    std::string product = "pi^2";
    for (unsigned int d = 0; d < dim; ++d)
      product += std::string("*") + (d == a || d == b ? "cos" : "sin") + "(pi*" + x[d] + ")";
    return product;
  }

  static std::string load()
  {
    std::string text;
    for (unsigned int a = 0; a < dim; ++a)
    {
      std::string others;
      for (unsigned int b = 0; b < dim; ++b)
        if (b != a)
          others += " - " + mixed(a, b);
      text += (a ? "; " : "") + std::to_string(dim) + "*mu*pi^2*" + phi() +
              " + (lambda + mu)*(pi^2*" + phi() + others + ")";
    }
    return text;
  }

  static std::string exact_solution()
  {
    std::string text;
    for (unsigned int a = 0; a < dim; ++a)
      text += (a ? "; " : "") + phi();
    return text;
  }

  static std::string exact_gradient()
  {
    std::string text;
    for (unsigned int a = 0; a < dim; ++a)
      text += (a ? "; " : "") + Defaults<dim>::exact_gradient();
    return text;
  }
};

const char* gradient_entry(const int dim)
{
  return dim == 1 ? "Exact derivative" : "Exact gradient";
}
} // namespace

template <int dim>
StaticProblem<dim>::StaticProblem(const unsigned int n_components)
  : n_components(n_components)
  , load(n_components == 1 ? Defaults<dim>::load() : ElasticDefaults<dim>::load())
  , exact_solution(n_components == 1 ? Defaults<dim>::exact_solution()
                                     : ElasticDefaults<dim>::exact_solution())
  , exact_gradient(n_components == 1 ? Defaults<dim>::exact_gradient()
                                     : ElasticDefaults<dim>::exact_gradient())
  , boundary(2 * dim)
{
}

template <int dim>
std::string StaticProblem<dim>::case_name() const
{
  if (dim == 1)
    return boundary_kind_names().name(boundary[0].kind) + "-" +
           boundary_kind_names().name(boundary[1].kind);
  for (const BoundaryDatum& datum : boundary)
    if (datum.kind != BoundaryKind::dirichlet)
      return "mixed";
  return "dirichlet";
}

template <int dim>
std::unique_ptr<dealii::Function<dim, double>>
StaticProblem<dim>::make_load(const Domain<dim>& domain) const
{
  return parse_expression(load, domain, "Static problem/Load", n_components);
}

template <int dim>
std::unique_ptr<dealii::Function<dim, double>>
StaticProblem<dim>::make_exact_solution(const Domain<dim>& domain) const
{
  return parse_expression(exact_solution, domain, "Static problem/Exact solution", n_components);
}

template <int dim>
std::unique_ptr<dealii::Function<dim, double>>
StaticProblem<dim>::make_exact_gradient(const Domain<dim>& domain) const
{
  return parse_expression(exact_gradient, domain,
                          std::string("Static problem/") + gradient_entry(dim), dim * n_components);
}

template <int dim>
std::string StaticProblem<dim>::case_names()
{
  return dim == 1 ? "dirichlet-dirichlet|dirichlet-neumann|neumann-dirichlet" : "dirichlet|mixed";
}

template <int dim>
StaticProblem<dim> StaticProblem<dim>::with_case(const std::string& name,
                                                 const Domain<dim>& domain) const
{
  StaticProblem problem = *this;
  if (dim > 1)
  {
    if (name == "dirichlet")
      for (BoundaryDatum& datum : problem.boundary)
        datum.kind = BoundaryKind::dirichlet;
    else if (problem.case_name() == "mixed")
      check_gradient(*make_exact_solution(domain), *make_exact_gradient(domain), domain,
                     "Static problem/Exact solution", "Static problem/Exact gradient");
    return problem;
  }

  const auto dash = name.find('-');
  const BoundaryKind kinds[] = {boundary_kind_names().value(name.substr(0, dash)),
                                boundary_kind_names().value(name.substr(dash + 1))};
  const auto u = make_exact_solution(domain);
  const auto du = make_exact_gradient(domain);
  if (kinds[0] == BoundaryKind::neumann || kinds[1] == BoundaryKind::neumann)
    check_gradient(*u, *du, domain, "Static problem/Exact solution",
                   "Static problem/Exact derivative");
  for (unsigned int end = 0; end < 2; ++end)
  {
    const dealii::Point<dim> x =
        dealii::Point<dim>::unit_vector(0) * (end == 0 ? 0.0 : domain.edge_lengths[0]);
    problem.boundary[end] = {kinds[end],
                             kinds[end] == BoundaryKind::dirichlet ? u->value(x) : du->value(x)};
  }
  return problem;
}

template <int dim>
void StaticProblem<dim>::declare_parameters(dealii::ParameterHandler& prm)
{
  prm.enter_subsection("Static problem");
  const std::string variables = dim == 1 ? "x" : dim == 2 ? "x, y" : "x, y, z";
  declare_entry(prm, "Load", Defaults<dim>::load(), dealii::Patterns::Anything(),
                std::string(dim == 1 ? "Distributed axial load f(x) of -EA u'' = f"
                                     : "Load f of -T lap u = f (elasticity: the body force f of "
                                       "-div sigma = f, one expression per component separated "
                                       "by ';', checked against the exact gradient)") +
                    ", in muparser syntax; it may use " + variables +
                    ", pi, L (the bar length, the first edge of a box, the half side of an "
                    "L-shape, the radius of a ball), T (also EA) and rho, and for elasticity "
                    "E, nu, lambda and mu. With 'Equation = elasticity', the three expressions "
                    "left at these defaults mean every component sin(pi x) sin(pi y) (sin(pi "
                    "z)) with its body force.");
  declare_entry(prm, "Exact solution", Defaults<dim>::exact_solution(),
                dealii::Patterns::Anything(),
                "Exact displacement u, against which errors are measured; same syntax.");
  if (dim == 1)
  {
    declare_entry(prm, "Exact derivative", Defaults<dim>::exact_gradient(),
                  dealii::Patterns::Anything(),
                  "u'(x), the derivative of the exact solution (checked against it): the "
                  "convergence study takes its neumann data from it.");
    const char* condition_documentation =
        "dirichlet prescribes the displacement u at this end; neumann prescribes the strain u' "
        "(EA u' is the end force). At least one end must be dirichlet.";
    for (const char* end : {"Left", "Right"})
    {
      declare_entry(prm, std::string(end) + " condition", "dirichlet",
                    boundary_kind_names().pattern(), condition_documentation);
      declare_entry(prm, std::string(end) + " value", "0", dealii::Patterns::Anything(),
                    "The prescribed u (dirichlet) or u' (neumann) at this end: a number or an "
                    "expression of pi, L, EA and rho, such as -1/pi.");
    }
  }
  else
  {
    declare_entry(prm, "Exact gradient", Defaults<dim>::exact_gradient(),
                  dealii::Patterns::Anything(),
                  "The gradient of the exact solution, its " + std::to_string(dim) +
                      " components separated by ';' (checked against it): the neumann data "
                      "du/dn come from it. Elasticity: " +
                      std::to_string(dim * dim) +
                      " components, du_x/dx, du_x/dy, ..., du_y/dx, ...: the tractions sigma . "
                      "n come from it.");
    declare_entry(prm, "Boundary conditions", "dirichlet", dealii::Patterns::Anything(),
                  "dirichlet prescribes u (the exact solution) on a part of the boundary, "
                  "neumann its normal derivative du/dn (from the exact gradient; T du/dn is the "
                  "traction; for elasticity the traction sigma . n), roller (elasticity, a "
                  "box face) the normal component of u and the tangential traction: one kind "
                  "for the whole boundary, or per part of a box 'part: kind', e.g. 'right: "
                  "neumann, top: neumann' (parts not named are dirichlet). The conditions must "
                  "hold every rigid-body motion (a scalar field: at least one part dirichlet); "
                  "a periodic part of the domain stays periodic whatever its kind here.");
  }
  prm.leave_subsection();
}

template <int dim>
StaticProblem<dim> StaticProblem<dim>::from_parameters(dealii::ParameterHandler& prm,
                                                       const Domain<dim>& domain)
{
  const unsigned int n_components = domain.n_components();
  StaticProblem problem(n_components);
  prm.enter_subsection("Static problem");
  // The scalar defaults stand for the elastic ones where the field is a displacement.
  const bool scalar_defaults = prm.get("Load") == Defaults<dim>::load() &&
                               prm.get("Exact solution") == Defaults<dim>::exact_solution() &&
                               prm.get(gradient_entry(dim)) == Defaults<dim>::exact_gradient();
  if (n_components == 1 || !scalar_defaults)
  {
    problem.load = prm.get("Load");
    problem.exact_solution = prm.get("Exact solution");
    problem.exact_gradient = prm.get(gradient_entry(dim));
  }
  if (dim == 1)
  {
    const auto end_value = [&](const std::string& end, const double x) {
      return parse_expression(prm.get(end + " value"), domain, "Static problem/" + end + " value")
          ->value(dealii::Point<dim>::unit_vector(0) * x);
    };
    problem.boundary = {
        {boundary_kind_names().value(prm.get("Left condition")), end_value("Left", 0.0)},
        {boundary_kind_names().value(prm.get("Right condition")),
         end_value("Right", domain.edge_lengths[0])}};
  }
  else
  {
    std::vector<std::string> parts;
    for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
      parts.push_back(domain.boundary_part_name(part));
    const auto kinds =
        parse_boundary_parts("Static problem/Boundary conditions", prm.get("Boundary conditions"),
                             parts, boundary_kind_names(), BoundaryKind::dirichlet);
    problem.boundary.assign(kinds.size(), BoundaryDatum());
    for (unsigned int part = 0; part < kinds.size(); ++part)
      problem.boundary[part].kind = kinds[part];
  }
  prm.leave_subsection();

  bool has_dirichlet = false;
  for (const BoundaryDatum& datum : problem.boundary)
    has_dirichlet = has_dirichlet || datum.kind == BoundaryKind::dirichlet;
  for (unsigned int part = 0; part < problem.boundary.size(); ++part)
    if (n_components == 1 && problem.boundary[part].kind == BoundaryKind::roller)
      throw InputError("entry 'Static problem/Boundary conditions': part '" +
                       domain.boundary_part_name(part) +
                       "' is a roller, which holds the normal component of a displacement; "
                       "the wave equation's field is a scalar: use dirichlet or neumann");
  if (!has_dirichlet && n_components == 1)
    throw InputError(
        dim == 1 ? "entries 'Static problem/Left condition' and 'Static problem/Right "
                   "condition' are both neumann: the solution is then not unique (any "
                   "constant may be added); set at least one end to dirichlet"
                 : "entry 'Static problem/Boundary conditions' makes the whole boundary neumann: "
                   "the solution is then not unique (any constant may be added); make at least "
                   "one part dirichlet");
  // The solution first: a user writes it before its load.
  const auto u = problem.make_exact_solution(domain);
  const auto gradient = problem.make_exact_gradient(domain);
  problem.make_load(domain);
  if (dim > 1 && problem.case_name() == "mixed")
    check_gradient(*u, *gradient, domain, "Static problem/Exact solution",
                   "Static problem/Exact gradient");
  if (n_components > 1)
  {
    const Equation<dim>& equation = *domain.equation;
    check_gradient(*u, *gradient, domain, "Static problem/Exact solution",
                   "Static problem/Exact gradient");
    check_load(
        *problem.make_load(domain), *gradient,
        [&](unsigned int a, unsigned int j, unsigned int b, unsigned int l) {
          return equation.stiffness_coefficient(a, j, b, l);
        },
        equation.stiffness_scale(domain), domain, "Static problem/Load",
        "Static problem/Exact gradient");
  }
  return problem;
}

template <int dim>
void StaticProblem<dim>::check(const Domain<dim>& domain) const
{
  if (n_components > 1)
    check_elastic_boundary(domain);
}

template <int dim>
void StaticProblem<dim>::check_elastic_boundary(const Domain<dim>& domain) const
{
  const std::string entry = "entry 'Static problem/Boundary conditions'";
  Domain<dim> held = domain;
  for (unsigned int part = 0; part < boundary.size(); ++part)
  {
    if (domain.condition(part) == BoundaryCondition::periodic)
      continue;
    const BoundaryKind kind = boundary[part].kind;
    if (kind == BoundaryKind::neumann && domain.condition(part) == BoundaryCondition::fixed)
      throw InputError(entry + ": part '" + domain.boundary_part_name(part) +
                       "' carries a traction, but 'Domain/Boundary' fixes it: a fixed face "
                       "takes a displacement (dirichlet), not a traction");
    if (kind == BoundaryKind::roller && domain.shape != Shape::box)
      throw InputError(entry + ": a roller of the static problem is a box face; this domain's "
                               "boundary is curved");
    held.conditions[part] = kind == BoundaryKind::dirichlet ? BoundaryCondition::fixed
                            : kind == BoundaryKind::roller  ? BoundaryCondition::roller
                                                            : BoundaryCondition::free;
  }
  const unsigned int n_rigid = domain.equation->n_rigid_modes(held);
  if (n_rigid > 0)
    throw InputError(entry + " leaves the body " + std::to_string(n_rigid) +
                     " rigid-body motion(s) (translations, rotations) it does not hold: the "
                     "static solution is then not unique; make enough parts dirichlet or "
                     "roller");
}

namespace error_norms
{
template <int dim>
double nodal_max(const std::vector<dealii::Point<dim>>& points,
                 const std::vector<double>& values,
                 const dealii::Function<dim, double>& exact)
{
  double error = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    error = std::max(error, std::abs(values[i] - exact.value(points[i])));
  return error;
}

template <int dim>
double nodal_max(const std::vector<dealii::Point<dim>>& points,
                 const std::vector<unsigned int>& components,
                 const std::vector<double>& values,
                 const dealii::Function<dim, double>& exact)
{
  if (components.empty())
    return nodal_max(points, values, exact);
  double error = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
    error = std::max(error, std::abs(values[i] - exact.value(points[i], components[i])));
  return error;
}

template <int dim>
double weighted_l2(const std::vector<dealii::Point<dim>>& points,
                   const std::vector<double>& values,
                   const std::vector<double>& weights,
                   const dealii::Function<dim, double>& exact)
{
  double squared = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    const double error = values[i] - exact.value(points[i]);
    squared += weights[i] * error * error;
  }
  return std::sqrt(squared);
}
} // namespace error_norms

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template struct StaticProblem<dim>;                                                              \
  template double error_norms::nodal_max(const std::vector<dealii::Point<dim>>&,                   \
                                         const std::vector<double>&,                               \
                                         const dealii::Function<dim, double>&);                    \
  template double error_norms::nodal_max(                                                          \
      const std::vector<dealii::Point<dim>>&, const std::vector<unsigned int>&,                    \
      const std::vector<double>&, const dealii::Function<dim, double>&);                           \
  template double error_norms::weighted_l2(const std::vector<dealii::Point<dim>>&,                 \
                                           const std::vector<double>&, const std::vector<double>&, \
                                           const dealii::Function<dim, double>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

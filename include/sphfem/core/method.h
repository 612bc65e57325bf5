#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/registry.h>
#include <sphfem/core/static_problem.h>

#include <deal.II/lac/vector.h>

#include <array>
#include <functional>
#include <map>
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

/// A method's first derivatives (the gradient) and Laplacian of a given function at its nodes
/// or particles.
template <int dim>
struct DerivativeSample
{
  std::vector<dealii::Point<dim>> coordinates;
  /// gradient[i][d]: the d-th component at point i.
  std::vector<std::array<double, dim>> gradient;
  std::vector<double> laplacian;
  /// The point lies outside the layer the boundary influences (for particles two supports,
  /// for elements the cells at the boundary).
  std::vector<bool> interior;
};

/// The static problem as a method poses it: A u = b on its unknowns (the matrix in
/// `system.A`, the solver layer's business), and what turns the solution into nodal values
/// and errors.
template <int dim>
struct StaticSystem
{
  MatrixPair system;
  dealii::Vector<double> rhs;
  std::function<StaticSolution<dim>(const dealii::Vector<double>& solution)> evaluate;
};

/// One way of discretising the domain: a finite element space, a particle operator, ...
/// A method never knows which study calls it; every study talks to it through this interface.
/// A kind is one class with a static declare_parameters(ParameterHandler&), in one file
/// with one registration line (SPHFEM_REGISTER_METHOD for every dimension).
template <int dim>
class Method
{
public:
  virtual ~Method() = default;

  /// Reads this kind's entries; `prm` is inside the configuration's subsection. Kinds without
  /// entries of their own need not override it.
  virtual void parse_parameters(dealii::ParameterHandler& prm);

  /// Checks the configuration against the domain before anything runs (a resolution the
  /// domain cannot mesh, say); throws InputError.
  virtual void check(const Domain<dim>& domain) const;

  /// Whether the kind linearises about the equation's pre-stress (Equation::prestress); the
  /// run refuses a pre-stressed domain for the others.
  virtual bool takes_prestress() const { return false; }

  /// Checks that the configuration can be built at resolution `n` (a study's `Resolutions`
  /// named by `entry`) beyond what the domain checks itself; throws InputError.
  virtual void check_resolution(const Domain<dim>& /*domain*/,
                                unsigned int /*n*/,
                                const std::string& /*entry*/) const
  {
  }

  /// One line for the terminal and the summary, e.g. "FE_Q(2), consistent mass, 100 elements".
  virtual std::string description(const Domain<dim>& domain) const = 0;

  /// The resolution the configuration asks for on `domain` (Domain::spacing says what it
  /// means: cells per edge, or refinements of a ball). Studies that sweep resolutions pass
  /// their own instead.
  virtual unsigned int resolution(const Domain<dim>& domain) const = 0;

  /// The polynomial degree p of a finite element method (its frequencies converge at 2p), or
  /// 0 for a particle method; plots draw the matching reference slopes.
  virtual unsigned int polynomial_degree() const { return 0; }

  /// A x = lambda B x on the free unknowns at resolution `n`, lambda = (omega / c)^2; with
  /// `with_strain` also DiscreteProblem::strain, which integration in time needs and a spectrum
  /// does not (it costs a pass over the gradient rows).
  virtual DiscreteProblem<dim>
  eigenproblem(const Domain<dim>& domain, unsigned int n, bool with_strain = false) const = 0;

  /// The static problem -T lap u = f with the problem's boundary conditions, as a linear
  /// system.
  virtual StaticSystem<dim> static_system(const Domain<dim>& domain,
                                          const StaticProblem<dim>& problem,
                                          unsigned int n) const = 0;

  /// The method's own approximations of the gradient and the Laplacian of f (formulas
  /// section 3 for particles; for elements L2 projections).
  virtual DerivativeSample<dim> derivatives(const Domain<dim>& domain,
                                            const dealii::Function<dim, double>& f,
                                            unsigned int n) const = 0;
};

template <int dim>
using MethodRegistry = Registry<Method<dim>>;
extern template class Registry<Method<1>>;
extern template class Registry<Method<2>>;
extern template class Registry<Method<3>>;

/// A method of the registered `kind` with its defaults and `entries` set, as its subsection of
/// a parameter file would configure it (for programs and tests that build methods directly).
template <int dim>
std::unique_ptr<Method<dim>> create_method(const std::string& kind,
                                           const std::map<std::string, std::string>& entries = {});
} // namespace sphfem

/// The line that makes a method kind, a class template Plugin<dim>, selectable by
/// `set Kind = name` in 1D, 2D and 3D.
#define SPHFEM_REGISTER_METHOD(Plugin, name, description)                                          \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Method<1>, Plugin<1>, Plugin##_1d, name, description)        \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Method<2>, Plugin<2>, Plugin##_2d, name, description)        \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Method<3>, Plugin<3>, Plugin##_3d, name, description)

/// The same for a kind that exists in 1D only, a class Plugin derived from Method<1>.
#define SPHFEM_REGISTER_METHOD_1D(Plugin, name, description)                                       \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Method<1>, Plugin, Plugin##_1d, name, description)

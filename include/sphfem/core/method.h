#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/registry.h>
#include <sphfem/core/static_problem.h>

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
struct Bar;

/// A method's first and second derivatives of a given function at its nodes or particles.
struct DerivativeSample
{
  std::vector<double> coordinates;
  std::vector<double> first;
  std::vector<double> second;
  /// The point lies outside the layer the ends influence (for particles two supports, for
  /// elements the end elements).
  std::vector<bool> interior;
};

/// One way of discretising the bar: a finite element space, a particle operator, ...
/// A method never knows which study calls it; every study talks to it through this interface.
/// A kind is one class with a static declare_parameters(ParameterHandler&), in one file
/// with one SPHFEM_REGISTER_METHOD line.
class Method
{
public:
  virtual ~Method() = default;

  /// Reads this kind's entries; `prm` is inside the configuration's subsection.
  virtual void parse_parameters(dealii::ParameterHandler& prm) = 0;

  /// One line for the terminal and the summary, e.g. "FE_Q(2), consistent mass, 100 elements".
  virtual std::string description() const = 0;

  /// The resolution the configuration asks for: the number of intervals of length h = L / n
  /// (elements for FEM, spacings between particles). Studies that sweep resolutions pass
  /// their own instead.
  virtual unsigned int resolution() const = 0;

  /// The polynomial degree p of a finite element method (its frequencies converge at 2p), or
  /// 0 for a particle method; plots draw the matching reference slopes.
  virtual unsigned int polynomial_degree() const { return 0; }

  /// A x = lambda B x on the free unknowns of `bar` at `intervals`, lambda = (omega / c)^2.
  virtual DiscreteProblem eigenproblem(const Bar& bar, unsigned int intervals) const = 0;

  /// Solves -EA u'' = f with the problem's end conditions and measures the error.
  virtual StaticSolution
  solve_static(const Bar& bar, const StaticProblem& problem, unsigned int intervals) const = 0;

  /// The method's own approximations of f' and f'' (formulas section 3 for particles; for
  /// elements the L2 projections of the derivatives of the L2 projection of f).
  virtual DerivativeSample derivatives(const Bar& bar,
                                       const dealii::Function<1, double>& f,
                                       unsigned int intervals) const = 0;
};

using MethodRegistry = Registry<Method>;
extern template class Registry<Method>;

/// A method of the registered `kind` with its defaults and `entries` set, as its subsection of
/// a parameter file would configure it (for programs and tests that build methods directly).
std::unique_ptr<Method> create_method(const std::string& kind,
                                      const std::map<std::string, std::string>& entries = {});
} // namespace sphfem

/// The one line that makes a method kind selectable by `set Kind = name`.
#define SPHFEM_REGISTER_METHOD(Plugin, name, description)                                          \
  SPHFEM_REGISTER_PLUGIN(::sphfem::Method, Plugin, name, description)

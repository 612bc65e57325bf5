#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/registry.h>
#include <sphfem/core/static_problem.h>

#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
struct Bar;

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

  /// A x = lambda B x on the free unknowns of `bar`, lambda = (omega / c)^2.
  virtual DiscreteProblem eigenproblem(const Bar& bar) const = 0;

  /// Solves -EA u'' = f with the problem's end conditions and measures the error.
  virtual StaticSolution solve_static(const Bar& bar, const StaticProblem& problem) const = 0;
};

using MethodRegistry = Registry<Method>;
extern template class Registry<Method>;
} // namespace sphfem

/// The one line that makes a method kind selectable by `set Kind = name`.
#define SPHFEM_REGISTER_METHOD(Plugin, name, description)                                          \
  SPHFEM_REGISTER_PLUGIN(::sphfem::Method, Plugin, name, description)

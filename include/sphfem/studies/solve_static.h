#pragma once

#include <sphfem/core/method.h>

namespace sphfem
{
/// The static problem solved by `method` at resolution n: its discrete system, then a sparse
/// direct solve in the solver layer, then the method's own evaluation of the errors.
template <int dim>
StaticSolution<dim> solve_static(const Method<dim>& method,
                                 const Domain<dim>& domain,
                                 const StaticProblem<dim>& problem,
                                 unsigned int n);
} // namespace sphfem

#include <sphfem/solvers/sparse_direct_solver.h>
#include <sphfem/studies/solve_static.h>

#include <deal.II/lac/vector.h>

namespace sphfem
{
template <int dim>
StaticSolution<dim> solve_static(const Method<dim>& method,
                                 const Domain<dim>& domain,
                                 const StaticProblem<dim>& problem,
                                 const unsigned int n)
{
  const StaticSystem<dim> system = method.static_system(domain, problem, n);
  return system.evaluate(solve_sparse_direct(system.system, system.rhs));
}

template StaticSolution<1>
solve_static(const Method<1>&, const Domain<1>&, const StaticProblem<1>&, unsigned int);
template StaticSolution<2>
solve_static(const Method<2>&, const Domain<2>&, const StaticProblem<2>&, unsigned int);
template StaticSolution<3>
solve_static(const Method<3>&, const Domain<3>&, const StaticProblem<3>&, unsigned int);
} // namespace sphfem

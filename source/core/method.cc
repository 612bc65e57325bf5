#include <sphfem/core/method.h>
#include <sphfem/solvers/sparse_direct_solver.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
template <int dim>
void Method<dim>::parse_parameters(dealii::ParameterHandler&)
{
}

template <int dim>
void Method<dim>::check(const Domain<dim>&) const
{
}

template <int dim>
StaticSolution<dim> solve_static(const Method<dim>& method,
                                 const Domain<dim>& domain,
                                 const StaticProblem<dim>& problem,
                                 const unsigned int n)
{
  const StaticSystem<dim> system = method.static_system(domain, problem, n);
  return system.evaluate(solve_sparse_direct(system.system, system.rhs));
}

template <int dim>
std::unique_ptr<Method<dim>> create_method(const std::string& kind,
                                           const std::map<std::string, std::string>& entries)
{
  const auto* entry = MethodRegistry<dim>::find(kind);
  AssertThrow(entry != nullptr,
              dealii::ExcMessage("no method kind '" + kind + "' in " + std::to_string(dim) + "D"));
  dealii::ParameterHandler prm;
  entry->declare_parameters(prm);
  for (const auto& [name, value] : entries)
    prm.set(name, value);
  auto method = entry->create();
  method->parse_parameters(prm);
  return method;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template class Method<dim>;                                                                      \
  template StaticSolution<dim> solve_static(const Method<dim>&, const Domain<dim>&,                \
                                            const StaticProblem<dim>&, unsigned int);              \
  template std::unique_ptr<Method<dim>> create_method(const std::string&,                          \
                                                      const std::map<std::string, std::string>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

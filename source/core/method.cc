#include <sphfem/core/method.h>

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
  template std::unique_ptr<Method<dim>> create_method(const std::string&,                          \
                                                      const std::map<std::string, std::string>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

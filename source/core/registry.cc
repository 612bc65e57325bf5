#include <sphfem/core/equation.h>
#include <sphfem/core/method.h>
#include <sphfem/core/registry.h>
#include <sphfem/core/study.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
template <class Interface>
std::map<std::string, typename Registry<Interface>::Entry>& Registry<Interface>::mutable_entries()
{
  // A function-local static: registration happens during static initialisation, in any order.
  static std::map<std::string, Entry> registered;
  return registered;
}

template <class Interface>
void Registry<Interface>::add(Entry entry)
{
  AssertThrow(mutable_entries().count(entry.name) == 0,
              dealii::ExcMessage("two plugins registered as '" + entry.name + "'"));
  std::string name = entry.name;
  mutable_entries().emplace(std::move(name), std::move(entry));
}

template <class Interface>
const std::map<std::string, typename Registry<Interface>::Entry>& Registry<Interface>::entries()
{
  return mutable_entries();
}

template <class Interface>
std::string Registry<Interface>::selection()
{
  std::string names;
  for (const auto& [name, entry] : entries())
    names += (names.empty() ? "" : "|") + name;
  return names;
}

template <class Interface>
std::string Registry<Interface>::documentation()
{
  std::string text;
  for (const auto& [name, entry] : entries())
    text += "\n" + name + ": " + entry.description;
  return text;
}

template <class Interface>
const typename Registry<Interface>::Entry* Registry<Interface>::find(const std::string& name)
{
  const auto found = entries().find(name);
  return found == entries().end() ? nullptr : &found->second;
}

template class Registry<Method<1>>;
template class Registry<Method<2>>;
template class Registry<Method<3>>;
template class Registry<Study<1>>;
template class Registry<Study<2>>;
template class Registry<Study<3>>;
template class Registry<Equation<1>>;
template class Registry<Equation<2>>;
template class Registry<Equation<3>>;
} // namespace sphfem

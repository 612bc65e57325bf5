#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// The plugins implementing `Interface` (method kinds, studies, per dimension), registered by
/// name when the library is loaded, as ASPECT does: the list of names becomes the
/// Patterns::Selection of the entry that chooses them, so that validation and documentation
/// come for free. Instantiated once, in source/core/registry.cc.
template <class Interface>
class Registry
{
public:
  struct Entry
  {
    std::string name;
    std::string description;
    /// Declares the plugin's own entries in the subsection the handler is in.
    std::function<void(dealii::ParameterHandler&)> declare_parameters;
    std::function<std::unique_ptr<Interface>()> create;
  };

  static void add(Entry entry);
  static const std::map<std::string, Entry>& entries();
  /// "a|b|c", for Patterns::Selection and Patterns::MultipleSelection.
  static std::string selection();
  /// Every name with its description, one per line, for an entry's documentation.
  static std::string documentation();
  /// nullptr if nothing has that name.
  static const Entry* find(const std::string& name);

private:
  static std::map<std::string, Entry>& mutable_entries();
};

/// Registers Plugin under `name` when constructed; see SPHFEM_REGISTER_METHOD.
template <class Interface, class Plugin>
struct Registration
{
  Registration(const char* name, const char* description)
  {
    Registry<Interface>::add({name, description, &Plugin::declare_parameters,
                              [] { return std::unique_ptr<Interface>(new Plugin()); }});
  }
};
} // namespace sphfem

/// Registers Plugin (a class implementing Interface) under `name`; `tag` makes the
/// registration object's name unique in its file.
#define SPHFEM_REGISTER_PLUGIN_IN(Interface, Plugin, tag, name, description)                       \
  namespace                                                                                        \
  {                                                                                                \
  const ::sphfem::Registration<Interface, Plugin> registration_of_##tag(name, description);        \
  }

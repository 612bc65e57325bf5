#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <sstream>

namespace sphfem
{
void declare_entry(dealii::ParameterHandler& prm,
                   const std::string& name,
                   const std::string& default_value,
                   const dealii::Patterns::PatternBase& pattern,
                   const std::string& documentation)
{
  // Free text needs no such line; its documentation says what it holds.
  const bool free_text = dynamic_cast<const dealii::Patterns::Anything*>(&pattern) != nullptr ||
                         dynamic_cast<const dealii::Patterns::List*>(&pattern) != nullptr;
  prm.declare_entry(name, default_value, pattern,
                    free_text ? documentation
                              : documentation + "\nAllowed: " +
                                    pattern.description(dealii::Patterns::PatternBase::Text) + ".");
}

bool PositiveDouble::match(const std::string& test_string) const
{
  std::istringstream in(test_string);
  double value;
  in >> value;
  if (in.fail())
    return false;
  std::string rest;
  in >> rest;
  return rest.empty() && std::isfinite(value) && value > 0.0;
}

std::string PositiveDouble::description(const OutputStyle style) const
{
  if (style == LaTeX)
    return "A floating point number $v$ such that $v > 0$";
  if (style == Text)
    return "A floating point number v such that v > 0";
  return "[Double > 0]";
}

std::unique_ptr<dealii::Patterns::PatternBase> PositiveDouble::clone() const
{
  return std::make_unique<PositiveDouble>();
}
} // namespace sphfem

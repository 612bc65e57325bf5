#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/parameter_handler.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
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
  // As deal.II converts it (strtod): a value that underflows to a subnormal number or
  // overflows is refused here rather than when it is read.
  const char* begin = test_string.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  if (end == begin || errno == ERANGE)
    return false;
  while (*end == ' ' || *end == '\t')
    ++end;
  return *end == '\0' && std::isfinite(value) && value > 0.0;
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

#include <sphfem/core/parameter_patterns.h>

#include <cmath>
#include <sstream>

namespace sphfem {
bool PositiveDouble::match(const std::string& test_string) const {
  std::istringstream in(test_string);
  double value;
  in >> value;
  if (in.fail())
    return false;
  std::string rest;
  in >> rest;
  return rest.empty() && std::isfinite(value) && value > 0.0;
}

std::string PositiveDouble::description(const OutputStyle style) const {
  if (style == LaTeX)
    return "A floating point number $v$ such that $v > 0$";
  if (style == Text)
    return "A floating point number v such that v > 0";
  return "[Double > 0]";
}

std::unique_ptr<dealii::Patterns::PatternBase> PositiveDouble::clone() const {
  return std::make_unique<PositiveDouble>();
}
} // namespace sphfem

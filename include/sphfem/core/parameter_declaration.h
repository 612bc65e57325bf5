#pragma once

#include <deal.II/base/patterns.h>

#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
/// ParameterHandler::declare_entry with the allowed values appended to the documentation, so
/// that the prm-style listing of --print-parameters and parameters.prm shows them too.
void declare_entry(dealii::ParameterHandler& prm,
                   const std::string& name,
                   const std::string& default_value,
                   const dealii::Patterns::PatternBase& pattern,
                   const std::string& documentation);

/// A real number strictly greater than zero (deal.II's Patterns::Double bounds are inclusive,
/// which would let a zero length through).
class PositiveDouble : public dealii::Patterns::PatternBase
{
public:
  bool match(const std::string& test_string) const override;
  std::string description(const OutputStyle style = Machine) const override;
  std::unique_ptr<dealii::Patterns::PatternBase> clone() const override;
};
} // namespace sphfem

#pragma once

#include <deal.II/base/patterns.h>

#include <memory>
#include <string>

namespace sphfem {
/// A real number strictly greater than zero (deal.II's Patterns::Double bounds are inclusive,
/// which would let a zero length through).
class PositiveDouble : public dealii::Patterns::PatternBase {
public:
  bool match(const std::string& test_string) const override;
  std::string description(const OutputStyle style = Machine) const override;
  std::unique_ptr<dealii::Patterns::PatternBase> clone() const override;
};
} // namespace sphfem

#pragma once

#include <sstream>
#include <string>

namespace sphfem
{
/// A number as the terminal and the summaries print it: six significant digits, the stream's
/// default.
inline std::string printed(const double value)
{
  std::ostringstream text;
  text << value;
  return text.str();
}
} // namespace sphfem

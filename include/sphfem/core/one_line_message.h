#pragma once

#include <string>

namespace dealii
{
class ExceptionBase;
}

namespace sphfem
{
/// `text` with every run of white space (deal.II indents and breaks its messages over
/// lines) turned into one space: a user gets one line.
std::string one_line(const std::string& text);

/// The additional information of a deal.II exception (without its source location), on one line.
std::string one_line(const dealii::ExceptionBase& error);
} // namespace sphfem

#include <sphfem/core/one_line_message.h>

#include <deal.II/base/exceptions.h>

#include <sstream>

namespace sphfem
{
std::string one_line(const std::string& text)
{
  std::istringstream words(text);
  std::string word, line;
  while (words >> word)
    line += (line.empty() ? "" : " ") + word;
  return line;
}

std::string one_line(const dealii::ExceptionBase& error)
{
  std::ostringstream message;
  error.print_info(message);
  return one_line(message.str());
}
} // namespace sphfem

#pragma once

#include <string>

namespace sphfem
{
/// A file a run produces, held in memory until the whole run has succeeded.
struct ResultFile
{
  std::string name;
  std::string content;
};
} // namespace sphfem

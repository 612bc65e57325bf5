#pragma once

#include <sphfem/core/selection_table.h>

#include <string>

namespace sphfem
{
/// How a part of the boundary is held during free vibration: fixed (u = 0, Dirichlet; its
/// unknowns are eliminated) or free (zero traction, Neumann).
enum class BoundaryCondition
{
  fixed,
  free
};

/// "fixed" or "free".
std::string to_string(BoundaryCondition condition);

/// The names of the entries that choose a BoundaryCondition.
const SelectionTable<BoundaryCondition>& boundary_condition_names();
} // namespace sphfem

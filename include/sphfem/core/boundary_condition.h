#pragma once

#include <sphfem/core/selection_table.h>

#include <string>

namespace sphfem
{
/// How a part of the boundary is held during free vibration.
enum class BoundaryCondition
{
  /// u = 0 (Dirichlet): its unknowns are eliminated.
  fixed,
  /// Zero traction (Neumann).
  free,
  /// u . n = 0 and zero tangential traction: the normal component is eliminated (elasticity).
  roller,
  /// Identified with the opposite face of a box: the two faces' unknowns are merged.
  periodic
};

/// "fixed", "free", "roller" or "periodic".
std::string to_string(BoundaryCondition condition);

/// The names of the entries that choose a BoundaryCondition.
const SelectionTable<BoundaryCondition>& boundary_condition_names();
} // namespace sphfem

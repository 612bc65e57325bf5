#include <sphfem/core/boundary_condition.h>

namespace sphfem
{
const SelectionTable<BoundaryCondition>& boundary_condition_names()
{
  static const SelectionTable<BoundaryCondition> names{{"fixed", BoundaryCondition::fixed},
                                                       {"free", BoundaryCondition::free},
                                                       {"roller", BoundaryCondition::roller},
                                                       {"periodic", BoundaryCondition::periodic}};
  return names;
}

std::string to_string(const BoundaryCondition condition)
{
  return boundary_condition_names().name(condition);
}
} // namespace sphfem

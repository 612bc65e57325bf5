#pragma once

#include <sphfem/core/selection_table.h>

#include <string>
#include <vector>

namespace sphfem
{
/// Reads an entry that gives a value to every part of a boundary: one value for all of them,
/// or "part: value, part: value" with the parts not named getting `unnamed`. Throws
/// InputError naming `entry` for an unknown part or value, or a part named twice.
template <typename Value>
std::vector<Value> parse_boundary_parts(const std::string& entry,
                                        const std::string& text,
                                        const std::vector<std::string>& parts,
                                        const SelectionTable<Value>& values,
                                        Value unnamed);
} // namespace sphfem

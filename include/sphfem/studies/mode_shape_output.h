#pragma once

#include <sphfem/core/field_output.h>
#include <sphfem/core/result_file.h>

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace sphfem
{
/// Fields at scattered points drawn as a contact sheet, one panel per field: lines against x
/// in 1D, coloured points in 2D, and in 3D the points near the mid-plane z = const of the
/// domain. Returns `name`.csv (x[, y, z] and one column per field, the points thinned to at
/// most 40000) and the gnuplot script `name`.gp that renders `name`.svg and `name`.png.
template <int dim>
std::vector<ResultFile> contact_sheet(const std::string& name,
                                      const std::string& title,
                                      const std::vector<dealii::Point<dim>>& points,
                                      const std::vector<Field>& fields);
} // namespace sphfem

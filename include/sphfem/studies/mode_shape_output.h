#pragma once

#include <sphfem/core/field_output.h>
#include <sphfem/core/result_file.h>

#include <deal.II/base/point.h>

#include <string>
#include <utility>
#include <vector>

namespace sphfem
{
/// Fields at scattered points drawn as a contact sheet, one panel per field: lines against x
/// in 1D, coloured points in 2D, and in 3D the points near the mid-plane z = const of the
/// domain. Returns `name`.csv (x[, y, z] and one column per field, the points thinned to at
/// most 40000) and the gnuplot script `name`.gp that renders `name`.svg and `name`.png.
/// The panels of a contact sheet for gnuplot: for its SVG and its PNG terminal a multiplot of
/// `panels` (each a title and its plot command, three to a row) of the given size each, titled
/// `title`, written to `name`.svg and `name`.png.
std::string sheet_panels(const std::string& name,
                         const std::string& title,
                         const std::vector<std::pair<std::string, std::string>>& panels,
                         unsigned int panel_width,
                         unsigned int panel_height);

template <int dim>
std::vector<ResultFile> contact_sheet(const std::string& name,
                                      const std::string& title,
                                      const std::vector<dealii::Point<dim>>& points,
                                      const std::vector<Field>& fields);
/// Displacements at the unknowns (points[i], components[i]) drawn as the deformed body, one
/// panel per field (dim >= 2): a tensor grid of nodes as its deformed grid lines over the
/// undeformed ones in grey, any other set as displaced points over the points at rest; in 3D
/// the layer of nodes nearest the mid-plane z = const, displaced in its plane. Each field is
/// scaled to a largest displacement of a tenth of the body. Returns `name`.csv (the rows x, y
/// and each field's deformed x, y; a grid in two blocks of lines) and `name`.gp.
template <int dim>
std::vector<ResultFile> deformed_sheet(const std::string& name,
                                       const std::string& title,
                                       const std::vector<dealii::Point<dim>>& points,
                                       const std::vector<unsigned int>& components,
                                       const std::vector<Field>& fields);
} // namespace sphfem

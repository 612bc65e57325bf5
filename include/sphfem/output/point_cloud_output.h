#pragma once

#include <sphfem/core/field_output.h>

#include <deal.II/base/point.h>

#include <memory>
#include <vector>

namespace sphfem
{
/// Fields given at scattered unknowns written as a VTU point cloud, one vertex per point and
/// the fields as point data, as deal.II writes zero-dimensional patches (its Particles::DataOut
/// does the same): the points of particles, of a spline's element corners, any set. Unknowns
/// that are the components of a vector field at the same point (components[i] of
/// `n_components` at positions[i]) make one vertex and one vector per field, so that
/// ParaView's Warp By Vector applies; components empty: one scalar per point. Every rank holds
/// every point, so the one file is the same on every rank.
template <int dim>
std::shared_ptr<const FieldOutput<dim>>
make_point_cloud_output(std::vector<dealii::Point<dim>> positions,
                        std::vector<unsigned int> components = {},
                        unsigned int n_components = 1);
} // namespace sphfem

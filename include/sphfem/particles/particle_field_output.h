#pragma once

#include <sphfem/core/field_output.h>

#include <deal.II/base/point.h>

#include <memory>
#include <vector>

namespace sphfem
{
/// Fields at particles written as a VTU point cloud (one vertex per particle, the fields as
/// point data), deal.II's zero-dimensional patches as its Particles::DataOut writes them. Every
/// rank holds every particle, so the one file is the same on every rank.
template <int dim>
std::shared_ptr<const FieldOutput<dim>>
make_particle_field_output(std::vector<dealii::Point<dim>> positions);
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/particles/mesh_node_particles.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>

#include <memory>

namespace sphfem
{
template <int dim>
ParticleSet<dim>
mesh_node_particles(const Domain<dim>& domain, const unsigned int n, const unsigned int degree)
{
  dealii::Triangulation<dim> triangulation;
  domain.make_mesh(triangulation, n);
  // FE_Q(p)'s support points are the Gauss-Lobatto points, so that the Gauss-Lobatto rule
  // lumps the mass; a curved boundary takes the isoparametric mapping, as the elements do.
  const dealii::FE_Q<dim> fe(degree);
  const dealii::MappingQ<dim> mapping(domain.shape == Shape::ball ? degree : 1);
  dealii::DoFHandler<dim> dof_handler(triangulation);
  dof_handler.distribute_dofs(fe);
  const unsigned int n_nodes = dof_handler.n_dofs();

  ParticleSet<dim> particles;
  particles.position.resize(n_nodes);
  dealii::DoFTools::map_dofs_to_support_points(mapping, dof_handler, particles.position);
  particles.volume.assign(n_nodes, 0.0);
  particles.faces.assign(n_nodes, 0);
  particles.normals.assign(n_nodes, dealii::Tensor<1, dim>());
  particles.spacing.fill(domain.spacing(n) / degree);

  const dealii::QGaussLobatto<dim> cell_rule(degree + 1);
  dealii::Quadrature<dim - 1> face_rule(1); // a vertex of the bar
  if constexpr (dim > 1)
    face_rule = dealii::QGaussLobatto<dim - 1>(degree + 1);
  dealii::FEValues<dim> cell_values(mapping, fe, cell_rule,
                                    dealii::update_values | dealii::update_JxW_values);
  dealii::FEFaceValues<dim> face_values(mapping, fe, face_rule,
                                        dealii::update_values | dealii::update_normal_vectors);
  std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto& cell : dof_handler.active_cell_iterators())
  {
    cell->get_dof_indices(dofs);
    cell_values.reinit(cell);
    for (unsigned int q = 0; q < cell_rule.size(); ++q)
      for (unsigned int i = 0; i < dofs.size(); ++i)
        particles.volume[dofs[i]] += cell_values.shape_value(i, q) * cell_values.JxW(q);
    for (const unsigned int face : cell->face_indices())
      if (cell->face(face)->at_boundary())
      {
        face_values.reinit(cell, face);
        // The shape function that is one at a face's quadrature point is that node's.
        for (unsigned int q = 0; q < face_rule.size(); ++q)
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (face_values.shape_value(i, q) > 0.5)
            {
              particles.faces[dofs[i]] |= 1u << cell->face(face)->boundary_id();
              particles.normals[dofs[i]] += face_values.normal_vector(q);
            }
      }
  }
  for (auto& normal : particles.normals)
    if (normal.norm() > 0.0)
      normal /= normal.norm();
  return particles;
}

template ParticleSet<1> mesh_node_particles(const Domain<1>&, unsigned int, unsigned int);
template ParticleSet<2> mesh_node_particles(const Domain<2>&, unsigned int, unsigned int);
template ParticleSet<3> mesh_node_particles(const Domain<3>&, unsigned int, unsigned int);
} // namespace sphfem

#include <sphfem/core/domain.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>

#include <algorithm>
#include <cmath>

namespace sphfem
{
template <int dim>
void Domain<dim>::make_mesh(dealii::Triangulation<dim, dim>& triangulation,
                            const unsigned int n) const
{
  switch (shape)
  {
  case Shape::box:
  {
    // n cells along the first edge and as many of the same length as fit along the others.
    std::vector<unsigned int> cells(dim);
    dealii::Point<dim> upper;
    for (unsigned int d = 0; d < dim; ++d)
    {
      cells[d] = std::max(1l, std::lround(n * edge_lengths[d] / edge_lengths[0]));
      upper[d] = edge_lengths[d];
    }
    if (dim == 1)
      // The 1D bar as it has always been meshed, so that its numbers do not move.
      dealii::GridGenerator::subdivided_hyper_cube(triangulation, n, 0.0, edge_lengths[0],
                                                   /*colorize=*/true);
    else
      dealii::GridGenerator::subdivided_hyper_rectangle(triangulation, cells, dealii::Point<dim>(),
                                                        upper, /*colorize=*/true);
    return;
  }
  case Shape::l_shape:
  {
    // deal.II removes the cells counted from the upper end of a direction given a negative
    // count and from the lower end given a positive one: -, +, - removes the quadrant x > 0,
    // y < 0 (octant x > 0, y < 0, z > 0).
    AssertThrow(dim > 1, dealii::ExcMessage("an L-shape has two or three dimensions"));
    const int half = n / 2;
    std::vector<int> removed(dim, -half);
    removed[dim > 1 ? 1 : 0] = half;
    dealii::Point<dim> lower, upper;
    for (unsigned int d = 0; d < dim; ++d)
    {
      lower[d] = -size;
      upper[d] = size;
    }
    dealii::GridGenerator::subdivided_hyper_L(triangulation, std::vector<unsigned int>(dim, n),
                                              lower, upper, removed);
    return;
  }
  case Shape::ball:
  {
    // deal.II puts a spherical manifold (id 0) on the boundary faces and manifold id 1 on the
    // cells next to it; a transfinite interpolation there keeps the refined cells regular
    // (step-65).
    dealii::GridGenerator::hyper_ball(triangulation, dealii::Point<dim>(), radius);
    dealii::TransfiniteInterpolationManifold<dim> interior;
    interior.initialize(triangulation);
    triangulation.set_manifold(1, interior);
    triangulation.refine_global(n);
    return;
  }
  }
}

template void Domain<1>::make_mesh(dealii::Triangulation<1, 1>&, unsigned int) const;
template void Domain<2>::make_mesh(dealii::Triangulation<2, 2>&, unsigned int) const;
template void Domain<3>::make_mesh(dealii::Triangulation<3, 3>&, unsigned int) const;
} // namespace sphfem

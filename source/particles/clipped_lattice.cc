#include <sphfem/core/domain.h>
#include <sphfem/particles/clipped_lattice.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/numbers.h>

#include <cmath>

namespace sphfem
{
namespace
{
/// Every point of the lattice x = -c + i dx (i = 0 .. n - 1 per direction), c the half side
/// and dx = 2 c / (n - 1).
template <int dim>
std::vector<dealii::Point<dim>> cube_lattice(const double half_side, const unsigned int n)
{
  const double dx = 2.0 * half_side / (n - 1);
  unsigned int total = 1;
  for (unsigned int k = 0; k < dim; ++k)
    total *= n;
  std::vector<dealii::Point<dim>> points(total);
  for (unsigned int index = 0; index < total; ++index)
    for (unsigned int k = 0, rest = index; k < dim; ++k, rest /= n)
    {
      const unsigned int i = rest % n;
      points[index][k] = i + 1 == n ? half_side : -half_side + i * dx;
    }
  return points;
}

/// The outward normals of the L-shape's faces through x: the outer faces |x_k| = a and the
/// re-entrant ones bounding the removed quadrant x > 0, y < 0 (z > 0), summed.
template <int dim>
dealii::Tensor<1, dim> l_shape_normal(const dealii::Point<dim>& x, const double a, const double dx)
{
  const double tolerance = 1e-9 * dx;
  dealii::Tensor<1, dim> normal;
  for (unsigned int k = 0; k < dim; ++k)
    if (std::abs(std::abs(x[k]) - a) < tolerance)
      normal[k] += x[k] > 0 ? 1.0 : -1.0;
  // Removed quadrant: sign s_k x_k > 0 for every k, s = (+1, -1, +1).
  const auto sign = [](const unsigned int k) { return k == 1 ? -1.0 : 1.0; };
  bool on_closure = true;
  for (unsigned int k = 0; k < dim; ++k)
    on_closure = on_closure && sign(k) * x[k] > -tolerance;
  if (on_closure)
    for (unsigned int k = 0; k < dim; ++k)
      if (std::abs(x[k]) < tolerance)
        normal[k] += sign(k); // the face x_k = 0 faces the removed quadrant
  return normal;
}

template <int dim>
std::vector<dealii::Point<dim>> sphere_points(const double radius, const double dx)
{
  const double pi = dealii::numbers::PI;
  std::vector<dealii::Point<dim>> points;
  if constexpr (dim == 2)
  {
    const unsigned int n = std::max(8l, std::lround(2.0 * pi * radius / dx));
    for (unsigned int k = 0; k < n; ++k)
      points.emplace_back(radius * std::cos(2.0 * pi * k / n), radius * std::sin(2.0 * pi * k / n));
  }
  else if constexpr (dim == 3)
  {
    // The Fibonacci spiral: equal areas 4 pi R^2 / n around the points.
    const unsigned int n = std::max(12l, std::lround(4.0 * pi * radius * radius / (dx * dx)));
    const double golden_angle = pi * (3.0 - std::sqrt(5.0));
    for (unsigned int k = 0; k < n; ++k)
    {
      const double z = 1.0 - (2.0 * k + 1.0) / n;
      const double ring = std::sqrt(1.0 - z * z);
      points.emplace_back(radius * ring * std::cos(golden_angle * k),
                          radius * ring * std::sin(golden_angle * k), radius * z);
    }
  }
  return points;
}
} // namespace

template <int dim>
ParticleSet<dim>
clipped_lattice(const Domain<dim>& domain, const unsigned int n, const bool half_boundary_volumes)
{
  AssertThrow(dim > 1 && domain.shape != Shape::box,
              dealii::ExcMessage("a clipped lattice is built on an L-shape or a ball"));
  ParticleSet<dim> particles;
  const double half_side = domain.shape == Shape::l_shape ? domain.size : domain.radius;
  const unsigned int n_per_edge = std::lround(2.0 * half_side / domain.spacing(n)) + 1;
  const double dx = 2.0 * half_side / (n_per_edge - 1);
  const double cell_volume = std::pow(dx, dim);
  particles.spacing.fill(dx);
  const auto add = [&](const dealii::Point<dim>& x, const double volume,
                       const dealii::Tensor<1, dim>& normal) {
    particles.position.push_back(x);
    particles.volume.push_back(volume);
    particles.faces.push_back(normal.norm() > 0.0 ? 1u : 0u);
    particles.normals.push_back(normal.norm() > 0.0 ? normal / normal.norm() : normal);
  };

  if (domain.shape == Shape::l_shape)
  {
    for (const auto& x : cube_lattice<dim>(half_side, n_per_edge))
    {
      if (!domain.contains(x))
        continue;
      double volume = cell_volume;
      if (half_boundary_volumes)
      {
        // The fraction of the cell around x in the domain: its 2^d sub-cells' centres.
        unsigned int inside = 0;
        for (unsigned int corner = 0; corner < (1u << dim); ++corner)
        {
          dealii::Point<dim> centre = x;
          for (unsigned int k = 0; k < dim; ++k)
            centre[k] += (corner & (1u << k) ? 0.25 : -0.25) * dx;
          inside += domain.contains(centre) ? 1 : 0;
        }
        volume *= static_cast<double>(inside) / (1u << dim);
      }
      add(x, volume, l_shape_normal(x, half_side, dx));
    }
    return particles;
  }

  for (const auto& x : cube_lattice<dim>(half_side, n_per_edge))
    if (x.norm() < domain.radius - 0.5 * dx)
      add(x, cell_volume, dealii::Tensor<1, dim>());
  const std::vector<dealii::Point<dim>> surface = sphere_points<dim>(domain.radius, dx);
  const double surface_volume =
      (domain.measure() - particles.size() * cell_volume) / surface.size();
  for (const auto& x : surface)
    add(x, surface_volume, x / domain.radius);
  return particles;
}

template ParticleSet<2> clipped_lattice(const Domain<2>&, unsigned int, bool);
template ParticleSet<3> clipped_lattice(const Domain<3>&, unsigned int, bool);
} // namespace sphfem

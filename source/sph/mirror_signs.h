#pragma once

// The signs of the mirror ghosts across the faces of a box and its periodic directions, which the
// particle kinds' operators and problems share; not a public header.

#include <sphfem/core/domain.h>

#include <array>

namespace sphfem::mirror
{
/// The ghosts' signs per face of a box: -1 (odd) where `is_held` (u given: fixed or
/// Dirichlet), +1 (even) elsewhere. Other domains have one boundary part and no mirror.
template <int dim, typename Predicate>
inline std::array<double, 2 * dim> mirror_signs(const Domain<dim>& domain, Predicate is_held)
{
  std::array<double, 2 * dim> sign;
  sign.fill(1.0);
  if (domain.shape == Shape::box)
    for (unsigned int face = 0; face < 2 * dim; ++face)
      sign[face] = is_held(face) ? -1.0 : 1.0;
  return sign;
}

/// The ghosts' signs for the spectrum: odd across the fixed faces.
template <int dim>
inline std::array<double, 2 * dim> fixed_face_signs(const Domain<dim>& domain)
{
  return mirror_signs<dim>(domain, [&](const unsigned int face) {
    return domain.condition(face) == BoundaryCondition::fixed;
  });
}

/// The directions of a box whose two faces are periodic.
template <int dim>
inline std::array<bool, dim> periodic_axes(const Domain<dim>& domain)
{
  std::array<bool, dim> periodic{};
  if (domain.shape == Shape::box)
    for (unsigned int k = 0; k < dim; ++k)
      periodic[k] = domain.condition(2 * k) == BoundaryCondition::periodic;
  return periodic;
}

/// The faces of a box that get mirror ghosts under the mirror treatment, as bits: every face of
/// a scalar field; the fixed and roller faces of a displacement, whose free faces are
/// traction-free surfaces that no even reflection of every component describes.
template <int dim>
inline unsigned int mirrored_faces(const Domain<dim>& domain)
{
  unsigned int faces = 0;
  for (unsigned int face = 0; face < 2 * dim; ++face)
    if (domain.n_components() == 1 || domain.shape != Shape::box ||
        domain.condition(face) != BoundaryCondition::free)
      faces |= 1u << face;
  return faces;
}

/// How far from a face ghosts (mirror or periodic images) are made: two kernel supports of the
/// largest smoothing length, the reach of an iterated operator, so that the ghosts a real
/// particle sees have complete neighbourhoods themselves.
inline double ghost_layer(const double support_factor, const double largest_smoothing_length)
{
  return 2 * support_factor * largest_smoothing_length;
}

} // namespace sphfem::mirror

#pragma once

#include <sphfem/core/boundary_condition.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
template <int dim, int spacedim>
class Triangulation;
} // namespace dealii

namespace sphfem
{
template <int dim>
class ExactSpectrum;
template <int dim>
class Equation;

/// The shapes a domain can have.
enum class Shape
{
  box,     ///< [0, L_1] x ... x [0, L_d]; the bar [0, L] in 1D
  l_shape, ///< (-a, a)^d minus one quadrant (octant)
  ball     ///< the disc or ball of radius R about the origin
};

/// The body every method discretises, in `dim` dimensions: its shape, the condition on each
/// part of its boundary, its density and the equation of its field with the rest of its
/// material: the scalar wave equation -T lap u = rho omega^2 u (formulas section 8),
/// c^2 = T / rho, or elasticity (section 12). The 1D bar is the box of one edge, T = EA and
/// rho the linear density rho_L.
///
/// Boundary parts are numbered as deal.II numbers the faces of a colourised box: 0 and 1 the
/// faces x = 0 and x = L_1 (left, right), 2 and 3 those normal to y (bottom, top), 4 and 5
/// those normal to z (front, back). The L-shape and the ball have one part, 0, the whole
/// boundary.
template <int dim>
class Domain
{
public:
  static constexpr int dimension = dim;

  Shape shape = Shape::box;
  /// Box edge lengths L_i.
  std::array<double, dim> edge_lengths;
  /// L-shape: the half side a.
  double size = 1.0;
  /// Ball: the radius R.
  double radius = 1.0;
  /// The condition of every boundary part, by part number.
  std::vector<BoundaryCondition> conditions;
  /// T (EA in 1D) of the wave equation.
  double tension = 1.0;
  /// rho (rho_L in 1D).
  double density = 1.0;
  /// The equation of motion with its own material entries; never null.
  std::shared_ptr<const Equation<dim>> equation;

  /// The unit box, every part fixed, the wave equation.
  Domain();

  /// The speed c of lambda = (omega / c)^2: sqrt(T / rho) for the wave equation, c_S for
  /// elasticity.
  double wave_speed() const;

  /// The components of the field: 1, or dim for a displacement.
  unsigned int n_components() const;

  unsigned int n_boundary_parts() const;
  /// "left", "right", "bottom", "top", "front", "back" for a box; "boundary" otherwise.
  std::string boundary_part_name(unsigned int part) const;
  BoundaryCondition condition(dealii::types::boundary_id part) const;

  /// The rigid-body modes of zero frequency the boundary leaves (a scalar field free or
  /// periodic everywhere has one, an elastic body up to 3 in 2D and 6 in 3D), which spectra
  /// report and skip.
  unsigned int n_rigid_modes() const;
  bool has_rigid_mode() const { return n_rigid_modes() > 0; }

  /// Points of boundary part `part` with the outward normal at each: enough of them to tell
  /// which rigid motions the part holds.
  std::vector<std::pair<dealii::Point<dim>, dealii::Tensor<1, dim>>>
  boundary_samples(unsigned int part) const;

  /// The length L expressions know: the first edge of a box (the bar length), the half side
  /// of an L-shape, the radius of a ball.
  double characteristic_length() const;

  /// Length, area or volume.
  double measure() const;

  bool contains(const dealii::Point<dim>& point) const;

  /// "fixed-fixed" in 1D (left-right); otherwise "fixed" when every part has the same
  /// condition, or "left fixed, right free, ...".
  std::string boundary_description() const;

  /// One line for the terminal and the summary, e.g. "Bar of length 1, EA = 1, rho_L = 1,
  /// fixed-fixed", with the equation's material for elasticity.
  std::string description() const;

  /// The exact spectrum of this domain (computed lazily, shared by copies, computed anew when
  /// the shape, its sizes or its conditions have changed).
  const ExactSpectrum<dim>& exact_spectrum() const;

  /// What a resolution n means here: "cells per edge" (box, L-shape) or "refinements" (ball).
  bool resolution_is_refinement_level() const;

  /// InputError naming `entry` unless n is a resolution this domain can mesh.
  void check_resolution(unsigned int n, const std::string& entry) const;

  /// The nominal spacing h of resolution n: L_1 / n for a box, 2a / n for an L-shape, and
  /// 2R / (3 2^n) for a ball (deal.II's coarse ball has three cells across a diameter).
  double spacing(unsigned int n) const;

  /// The mesh of resolution n: a box with n cells along its first edge and proportionally many
  /// along the others, boundary ids by part; an L-shape with n cells along each side of
  /// (-a, a)^d, the quadrant x > 0, y < 0 (and z > 0 in 3D) removed; deal.II's ball refined n
  /// times, a spherical manifold on its boundary and a transfinite interpolation inside.
  void make_mesh(dealii::Triangulation<dim, dim>& triangulation, unsigned int n) const;

  /// Points at which a derivative is checked against its function: x = k L / 10, k = 0..10 in
  /// 1D; a grid of 5^d points in the bounding box, those inside the domain, otherwise.
  std::vector<dealii::Point<dim>> sample_points() const;

  /// The constants an expression may use: pi, L, T, EA (= T) and rho, for a box in 2D and 3D
  /// its other edges L_2 and L_3, and the equation's own (E, nu, lambda and mu for
  /// elasticity).
  std::map<std::string, double> expression_constants() const;

  /// Declares `Equation`, `subsection Equation <name>` of every equation, `subsection Domain`
  /// (and in 1D `subsection Bar`, today's way to give the bar).
  static void declare_parameters(dealii::ParameterHandler& prm);

  /// Reads them; throws InputError naming the entry for anything inconsistent (a face of a
  /// box given for a ball, both Bar and Domain in 1D, a periodic face whose opposite face is
  /// not periodic, a material entry of the other equation, ...).
  static Domain from_parameters(dealii::ParameterHandler& prm);

private:
  /// What the cached spectrum was computed for.
  std::string geometry_key() const;
  mutable std::shared_ptr<const ExactSpectrum<dim>> spectrum;
  mutable std::string spectrum_key;
};
} // namespace sphfem

#pragma once

#include <sphfem/core/boundary_condition.h>

#include <deal.II/base/point.h>

#include <Eigen/Dense>

#include <array>
#include <limits>
#include <memory>
#include <vector>

namespace sphfem
{
/// The exact eigenvalues lambda = k^2 of -lap u = lambda u that hold one value: a single mode,
/// or k modes of equal eigenvalue (a degenerate cluster, such as the pair (1, 2), (2, 1) of the
/// unit square or the cos / sin pair of a disc).
struct ExactCluster
{
  /// k = sqrt(lambda) = omega / c.
  double wavenumber;
  unsigned int multiplicity;
  /// The number of its first mode, counted with multiplicity from 1 (the rigid-body mode of a
  /// free body is not counted): the cluster holds modes first_mode .. first_mode + multiplicity
  /// - 1.
  unsigned int first_mode;
  /// Position of the cluster in the list of all clusters, from 0 (for the shapes).
  unsigned int index;
};

/// The exact free-vibration spectrum of the scalar wave equation (formulas section 8) on a
/// domain: the eigenvalues with their multiplicities, in increasing order, and where they are
/// known the shapes of the modes, for identifying computed modes. Computed on demand, as many
/// as asked for, never typed in (except the L-shape's five reference eigenvalues).
template <int dim>
class ExactSpectrum
{
public:
  /// The box [0, L_1] x ... x [0, L_d] with the condition of its lower face (x_i = 0) and its
  /// upper face (x_i = L_i) in each direction i. Per direction: fixed-fixed k_i = m pi / L_i,
  /// m >= 1, shape sin(k_i x_i); free-free k_i = m pi / L_i, m >= 0, cos(k_i x_i); fixed-free
  /// k_i = (2m - 1) pi / (2 L_i), sin(k_i x_i); free-fixed the same k_i with cos(k_i x_i).
  /// k^2 = sum_i k_i^2; equal sums (relative 1e-12) form one cluster. The mode of index 0 in
  /// every direction of an all-free box is the rigid-body mode.
  static ExactSpectrum
  box(const std::array<double, dim>& lengths,
      const std::array<std::array<BoundaryCondition, 2>, dim>& lower_upper_conditions);

  /// The disc (dim = 2) or ball (dim = 3) of `radius` centred at the origin, its whole boundary
  /// fixed or free. Disc: k = j_{m,s} / R, the zeros of J_m (fixed) or J_m' (free), shapes
  /// J_m(k r) cos(m theta) and J_m(k r) sin(m theta) (multiplicity 2 for m >= 1). Ball: k =
  /// z_{l,s} / R, the zeros of the spherical Bessel function j_l (fixed) or j_l' (free), shapes
  /// j_l(k r) times the 2l + 1 real spherical harmonics of degree l. The zero of J_0' (of j_0')
  /// at 0 is the rigid-body mode of a free disc (ball).
  static ExactSpectrum ball(double radius, BoundaryCondition condition);

  /// The L-shaped membrane (-a, a)^2 minus one quadrant, fixed (dim = 2 only; throws a
  /// dealii::ExceptionBase in 1D and 3D): no closed form; the first five eigenvalues of Fox,
  /// Henrici and Moler (1967) and Betcke and Trefethen (2005) scaled by 1 / a^2, no shapes.
  static ExactSpectrum l_shape(double size);

  /// No exact spectrum at all (for example a free L-shape): no modes, no shapes.
  static ExactSpectrum unknown();

  ExactSpectrum(const ExactSpectrum&);
  ExactSpectrum& operator=(const ExactSpectrum&);
  ~ExactSpectrum();

  /// Whether the body is free on its whole boundary: lambda = 0 with a constant shape.
  bool has_rigid_mode() const;

  /// Whether shapes() exists (not for the L-shape).
  bool has_shapes() const;

  /// How many modes are known: infinitely many (the largest unsigned int) except for the
  /// L-shape (5) and an unknown spectrum (0).
  unsigned int n_known_modes() const;

  /// The clusters that hold modes 1 .. n (whole clusters, so they may hold a few more than n
  /// modes; fewer if fewer are known), in increasing order.
  std::vector<ExactCluster> lowest(unsigned int n) const;

  /// The clusters with wavenumbers in [k_low, k_high], in increasing order.
  std::vector<ExactCluster> between(double k_low, double k_high) const;

  /// The wavenumber of mode n (n >= 1, counted with multiplicity); NaN beyond the known modes.
  double wavenumber(unsigned int n) const;

  /// The shapes of the cluster's modes at `points`, one column per mode (points x
  /// multiplicity), not normalised; any basis of the cluster's eigenspace. Only where
  /// has_shapes().
  Eigen::MatrixXd shapes(const ExactCluster& cluster,
                         const std::vector<dealii::Point<dim>>& points) const;

  /// Which modes of the cluster (in the order of the columns of shapes()) a tensor grid with
  /// counts[i] unknowns along direction i resolves: for a box, those whose 1D mode number along
  /// every direction i (from 1; a free-free direction's constant is the first) is at most
  /// counts[i]; the grid samples a higher one as an alias of a lower one. Every mode of other
  /// shapes.
  std::vector<bool> resolved_by(const ExactCluster& cluster,
                                const std::array<unsigned int, dim>& counts) const;

  /// The constant shape of the rigid-body mode at `points` (a column of ones).
  Eigen::MatrixXd rigid_mode_shape(const std::vector<dealii::Point<dim>>& points) const;

private:
  struct Implementation;
  explicit ExactSpectrum(std::unique_ptr<Implementation> implementation);
  std::unique_ptr<Implementation> implementation;
};
} // namespace sphfem

#pragma once

#include <sphfem/core/boundary_condition.h>

#include <deal.II/base/point.h>

#include <Eigen/Dense>

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace sphfem
{
/// The exact eigenvalues lambda = k^2 that hold one value: a single mode, or k modes of equal
/// eigenvalue (a degenerate cluster, such as the pair (1, 2), (2, 1) of the
/// unit square or the cos / sin pair of a disc).
struct ExactCluster
{
  /// k = sqrt(lambda) = omega / c.
  double wavenumber;
  unsigned int multiplicity;
  /// The number of its first mode, counted with multiplicity from 1 (the rigid-body modes of a
  /// free body are not counted): the cluster holds modes first_mode .. first_mode + multiplicity
  /// - 1.
  unsigned int first_mode;
  /// Position of the cluster in the list of all clusters, from 0 (for the shapes).
  unsigned int index;
};

/// The exact free-vibration spectrum of a domain: the eigenvalues lambda = (omega / c)^2 with
/// their multiplicities, in increasing order, and where they are known the shapes of the
/// modes, for identifying computed modes: of the scalar wave equation (formulas section 8,
/// c^2 = T / rho) or of elasticity (formulas section 12, c = c_S), whose modes carry a branch
/// label (P, S, or a Rayleigh-Lamb family and order). Computed on demand, as many as asked
/// for, never typed in (except the L-shape's five reference eigenvalues).
template <int dim>
class ExactSpectrum
{
public:
  /// The scalar wave on the box [0, L_1] x ... x [0, L_d] with the condition of its lower face
  /// (x_i = 0) and its upper face (x_i = L_i) in each direction i. Per direction: fixed-fixed
  /// k_i = m pi / L_i, m >= 1, shape sin(k_i x_i); free-free k_i = m pi / L_i, m >= 0,
  /// cos(k_i x_i); fixed-free k_i = (2m - 1) pi / (2 L_i), sin(k_i x_i); free-fixed the same
  /// k_i with cos(k_i x_i); periodic k_i = 2 pi m / L_i of either sign, the modes of +-k
  /// together the cos and sin of the phase k . x. k^2 = sum_i k_i^2; equal sums (relative
  /// 1e-12) form one cluster. The mode of index 0 in every direction of a box free or periodic
  /// everywhere is the rigid-body mode.
  static ExactSpectrum
  box(const std::array<double, dim>& lengths,
      const std::array<std::array<BoundaryCondition, 2>, dim>& lower_upper_conditions);

  /// Elasticity on a box each of whose directions is roller-roller or periodic (`periodic`),
  /// lambda = (omega / c_S)^2, `speed_ratio` = c_P / c_S: per wave vector k one P mode,
  /// lambda = (c_P / c_S)^2 |k|^2, and S modes, lambda = |k|^2, as many as the components that
  /// can move less one; a translation along each periodic direction is a rigid-body mode.
  /// A diagonal pre-stress, `normal_stress`[d] = sigma_0 dd / mu, adds sum_d sigma_0 dd k_d^2 /
  /// mu to every mode.
  static ExactSpectrum elastic_box(const std::array<double, dim>& lengths,
                                   const std::array<bool, dim>& periodic,
                                   double speed_ratio,
                                   const std::array<double, dim>& normal_stress = {});

  /// The Rayleigh-Lamb strip [0, length] x [0, thickness] (dim = 2), periodic in x, its faces
  /// y = 0 and y = thickness free; lambda = (omega / c_S)^2, `speed_ratio` = c_P / c_S. Its
  /// two translations are rigid-body modes.
  static ExactSpectrum lamb_strip(double length, double thickness, double speed_ratio);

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

  /// Reference wavenumbers with no closed form behind them (a converged discretisation's, for
  /// example), each a mode of its own, no shapes.
  static ExactSpectrum reference(const std::vector<double>& wavenumbers,
                                 unsigned int n_rigid_modes = 0);

  /// No exact spectrum at all (for example a free L-shape or a cantilever): no modes, no
  /// shapes, only the number of rigid-body modes the boundary leaves.
  static ExactSpectrum unknown(unsigned int n_rigid_modes = 0);

  /// A copy shares no cache with the original: the queries extend caches, so that one spectrum
  /// is queried from one thread at a time, and copies from as many.
  ExactSpectrum(const ExactSpectrum&);
  ExactSpectrum& operator=(const ExactSpectrum&);
  ~ExactSpectrum();

  /// How many rigid-body modes (lambda = 0) the body has: 1 for a scalar field free
  /// everywhere, up to 3 (2D) or 6 (3D) for an elastic body; spectra report and skip them.
  unsigned int n_rigid_modes() const;
  bool has_rigid_mode() const { return n_rigid_modes() > 0; }

  /// Whether shapes() exists (not for the L-shape).
  bool has_shapes() const;

  /// Whether the modes carry branch labels (elasticity).
  bool has_branches() const;

  /// The largest ratio of a mode's wavenumber omega / c to the wavenumber of its shape in
  /// space: 1 for the scalar wave, c_P / c_S for elasticity. A grid resolving shapes up to
  /// a spatial wavenumber resolves modes up to this times it.
  double largest_speed_ratio() const;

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

  /// The shapes of the cluster's modes, one column per mode (rows x multiplicity), not
  /// normalised; any basis of the cluster's eigenspace. Row i is the component
  /// components[i] of the displacement at points[i] (components empty: the scalar field, or
  /// component 0). Only where has_shapes().
  Eigen::MatrixXd shapes(const ExactCluster& cluster,
                         const std::vector<dealii::Point<dim>>& points,
                         const std::vector<unsigned int>& components = {}) const;

  /// The branch of each of the cluster's modes, in the order of the columns of shapes():
  /// "P", "S", "S0", "A1", ...; empty strings for the scalar wave.
  std::vector<std::string> branches(const ExactCluster& cluster) const;

  /// The branch of mode n (counted with multiplicity from 1) as branches() lists it; empty
  /// for the scalar wave or beyond the known modes.
  std::string branch(unsigned int n) const;

  /// Which modes of the cluster (in the order of the columns of shapes()) a tensor grid with
  /// counts[i] unknowns along direction i resolves: for a box, those whose 1D mode number along
  /// every direction i (from 1; a free-free direction's constant is the first) is at most
  /// counts[i], in a periodic direction |m| at most counts[i] / 2; the grid samples a higher
  /// one as an alias of a lower one. Every mode of other shapes.
  std::vector<bool> resolved_by(const ExactCluster& cluster,
                                const std::array<unsigned int, dim>& counts) const;

  /// The shapes of the rigid-body modes (one column each) at `points` and `components`, as
  /// shapes() takes them: a column of ones for a scalar field, translations for a solid.
  Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                    const std::vector<unsigned int>& components = {}) const;

private:
  struct Implementation;
  explicit ExactSpectrum(std::unique_ptr<Implementation> implementation);
  std::unique_ptr<Implementation> implementation;
};
} // namespace sphfem

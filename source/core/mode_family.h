#pragma once

// The families of exact modes an ExactSpectrum lists and caches; not a public header.

#include <sphfem/core/boundary_condition.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <Eigen/Dense>

#include <array>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

namespace sphfem
{
/// Modes of one eigenvalue from one family: a single mode, the cos / sin pair of a periodic
/// direction or of a disc, the 2l + 1 modes of a ball.
template <int dim>
struct ModeGroup
{
  /// lambda = (omega / c)^2 and k = sqrt(lambda).
  double eigenvalue = 0.0;
  double wavenumber = 0.0;
  unsigned int multiplicity = 1;
  /// Box: the mode index in each direction (of either sign in a periodic direction); disc or
  /// ball: the order in indices[0]; Rayleigh-Lamb strip: the index along x in indices[0].
  std::array<int, dim> indices{};
  /// Box and strip: the wavenumber k_i of each direction.
  std::array<double, dim> direction_wavenumbers{};
  /// Elastic plane-wave modes: the amplitude b (unit); thickness modes of a strip: the
  /// direction of the displacement.
  dealii::Tensor<1, dim> amplitude;
  /// The family's own distinction (Rayleigh-Lamb: 0 symmetric, 1 antisymmetric; an elastic
  /// box: which of the shear amplitudes).
  int variant = 0;
  /// "" for the scalar wave; "P", "S", "S0", "A1", ... for elasticity.
  std::string branch;

  bool operator<(const ModeGroup& other) const
  {
    if (eigenvalue != other.eigenvalue)
      return eigenvalue < other.eigenvalue;
    return std::tie(indices, variant) < std::tie(other.indices, other.variant);
  }
};

/// One closed form of free vibration: every mode below a wavenumber, and the shapes of a
/// mode at given points and components.
template <int dim>
class ModeFamily
{
public:
  virtual ~ModeFamily() = default;

  /// Every group of wavenumber at most `bound`, in any order. May cache what it finds (the
  /// roots of a characteristic function), so that one family is not used from two threads.
  virtual std::vector<ModeGroup<dim>> modes_below(double bound) const = 0;

  /// A copy with caches of its own, which another thread may use.
  virtual std::shared_ptr<const ModeFamily<dim>> clone() const = 0;

  /// The group's shapes (`group.multiplicity` columns) at the points, each value the
  /// component components[i] of the displacement at points[i] (components empty: 0).
  virtual void shapes(const ModeGroup<dim>& group,
                      const std::vector<dealii::Point<dim>>& points,
                      const std::vector<unsigned int>& components,
                      Eigen::Ref<Eigen::MatrixXd> columns) const = 0;

  /// Which of the group's shapes a tensor grid with counts[i] distinct coordinates along
  /// direction i resolves; all by default.
  virtual std::vector<bool> resolved_by(const ModeGroup<dim>& group,
                                        const std::array<unsigned int, dim>& counts) const
  {
    (void)counts;
    return std::vector<bool>(group.multiplicity, true);
  }

  /// Length, area or volume (for Weyl's estimate of how far to look).
  virtual double volume() const = 0;
  /// Modes per wavenumber shell relative to one scalar field (for the same estimate).
  virtual double modes_per_scalar_mode() const { return 1.0; }

  /// The largest ratio of a mode's wavenumber omega / c to its spatial wavenumber: 1 for the
  /// scalar wave, c_P / c_S for elasticity.
  virtual double largest_speed_ratio() const { return 1.0; }

  /// The rigid-body modes: how many, and their shapes (one column each).
  virtual unsigned int n_rigid_modes() const = 0;
  virtual Eigen::MatrixXd rigid_mode_shapes(const std::vector<dealii::Point<dim>>& points,
                                            const std::vector<unsigned int>& components) const = 0;
};

/// The scalar wave on a box with fixed, free or periodic faces (formulas section 8).
template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_box_modes(const std::array<double, dim>& lengths,
               const std::array<std::array<BoundaryCondition, 2>, dim>& conditions);

/// Elasticity on a box whose directions are roller-roller or periodic (formulas section 12).
template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_elastic_box_modes(const std::array<double, dim>& lengths,
                       const std::array<bool, dim>& periodic,
                       double speed_ratio,
                       const std::array<double, dim>& normal_stress);

/// The scalar wave on a disc or ball (formulas section 8).
template <int dim>
std::unique_ptr<ModeFamily<dim>> make_radial_modes(double radius, BoundaryCondition condition);

/// The Rayleigh-Lamb strip: periodic in x, free faces y = 0, H (formulas section 12).
template <int dim>
std::unique_ptr<ModeFamily<dim>>
make_lamb_modes(double length, double thickness, double speed_ratio);
} // namespace sphfem

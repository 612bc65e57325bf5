#pragma once

#include <deal.II/base/point.h>

#include <Eigen/Dense>

#include <memory>
#include <vector>

namespace sphfem
{
/// The mode shapes of a converged reference discretisation (where a domain has no closed
/// form), sampled at the unknowns of another: each point takes the reference's value of its
/// component at the reference node nearest it. On a reference much finer than the sampled
/// discretisation this is what identifying modes by their MAC needs, and asks nothing of the
/// reference but its unknowns' positions and components.
template <int dim>
class ReferenceShapes
{
public:
  /// modes[m][i]: mode m's value at coordinates[i], component components[i] (components
  /// empty: a scalar field).
  ReferenceShapes(const std::vector<dealii::Point<dim>>& coordinates,
                  const std::vector<unsigned int>& components,
                  std::vector<std::vector<double>> modes);
  ReferenceShapes(ReferenceShapes&&) noexcept;
  ~ReferenceShapes();

  unsigned int n_modes() const { return modes.size(); }

  /// Row i, column m: mode m at points[i], component components[i] (components empty: 0);
  /// 0 for a component the reference has no unknown of.
  Eigen::MatrixXd sampled(const std::vector<dealii::Point<dim>>& points,
                          const std::vector<unsigned int>& components) const;

private:
  std::vector<std::vector<double>> modes;
  /// The nearest-node search, one tree per component.
  struct Search;
  std::unique_ptr<Search> search;
};
} // namespace sphfem

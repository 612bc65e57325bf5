#pragma once

#include <sphfem/sph/particle_operators.h>

#include <string>
#include <vector>

namespace sphfem
{
class Kernel;
struct ParticleSet;

/// A projection function q^power W^(derivative)(r), q = |r| / h (or the signed r / h),
/// W' and W'' being the x-derivatives of W(x - x_i) at x_j, as in formulas section 1.
struct ProjectionFunction
{
  unsigned int power = 0;
  unsigned int derivative = 0;
  bool signed_power = false;

  /// Values at every neighbour.
  Eigen::VectorXd values(const Neighbourhood& neighbourhood) const;

  /// "W", "W'", "q^2 W'", ...
  std::string name() const;

  /// Reads "W", "W'", "W''", "q W", "q^2 W'", ...; throws InputError otherwise.
  static ProjectionFunction parse(const std::string& text);
};

/// The projection family of formulas section 3 (FPM, MSPH, the seed's proposal): the Taylor
/// expansion of A_j - A_i about x_i to order m, projected on m functions; one m x m solve per
/// particle gives the rows of D1 and D2.
ParticleOperators projection_operators(const ParticleSet& particles,
                                       const Kernel& kernel,
                                       const std::vector<ProjectionFunction>& functions);
} // namespace sphfem

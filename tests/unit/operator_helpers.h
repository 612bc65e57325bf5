#pragma once

#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/brookshaw_sph.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/cspm.h>
#include <sphfem/sph/fpm.h>
#include <sphfem/sph/mfpm_corrected.h>
#include <sphfem/sph/projection.h>
#include <sphfem/sph/rkpm.h>

#include <deal.II/lac/vector.h>

#include <functional>
#include <vector>

namespace sphfem::testing
{
/// An operator family under test, by the name of its method kind and option.
struct OperatorCase
{
  std::string name;
  std::function<ParticleOperators<1>(const ParticleSet<1>&, const Kernel&)> build;
  unsigned int exact_degree_second; ///< highest polynomial degree D2 differentiates exactly
};

inline const OperatorCase mfpm_case{"mfpm",
                                    [](const ParticleSet<1>& p, const Kernel& k) {
                                      return projection_operators<1>(p, k, {{0, 0}, {0, 1}}, 2);
                                    },
                                    2};
inline const OperatorCase corrected_a_case{"mfpm_corrected_a",
                                           [](const ParticleSet<1>& p, const Kernel& k) {
                                             return mfpm_corrected_operators(
                                                 p, k, MfpmCorrection::moment_corrected);
                                           },
                                           2};
inline const OperatorCase corrected_b_case{"mfpm_corrected_b",
                                           [](const ParticleSet<1>& p, const Kernel& k) {
                                             return mfpm_corrected_operators(
                                                 p, k, MfpmCorrection::third_order);
                                           },
                                           3};

/// `matrix` applied to f at the particles.
inline std::vector<double> apply(const dealii::SparseMatrix<double>& matrix,
                                 const ParticleSet<1>& particles,
                                 const std::function<double(double)>& f)
{
  dealii::Vector<double> values(particles.size()), result(particles.size());
  for (unsigned int j = 0; j < particles.size(); ++j)
    values[j] = f(particles.position[j][0]);
  matrix.vmult(result, values);
  return {result.begin(), result.end()};
}

inline ParticleSet<1> particles_with_ratio(ParticleSet<1> particles, const double ratio)
{
  particles.set_smoothing_lengths(ratio);
  return particles;
}
} // namespace sphfem::testing

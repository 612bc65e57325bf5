#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/fpm.h>
#include <sphfem/sph/particle_method.h>

namespace sphfem
{
ParticleOperators fpm_operators(const ParticleSet& particles, const Kernel& kernel)
{
  return assemble_rows(particles, kernel, [](const Neighbourhood& nb) {
    Eigen::MatrixXd psi(3, nb.size());
    psi << nb.value.transpose(), nb.first_derivative.transpose(), nb.second_derivative.transpose();
    const Eigen::MatrixXd rows = solve_moment_system(nb, psi, {0, 1, 2}, false);
    return OperatorRows{rows.row(1).transpose(), rows.row(2).transpose()};
  });
}

namespace
{
class Fpm : public ParticleMethod
{
protected:
  std::string operator_description() const override { return "FPM"; }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return fpm_operators(particles, kernel);
  }
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(Fpm,
                          "fpm",
                          "finite particle method of Liu, Xie and Liu: (A, A', A'') from a 3 x 3 "
                          "projection on (W, W', W'')")
} // namespace sphfem

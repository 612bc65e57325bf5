#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/fpm.h>
#include <sphfem/sph/particle_method.h>

namespace sphfem
{
ParticleOperators fpm_operators(const ParticleSet& particles, const Kernel& kernel)
{
  const NeighbourList neighbours(particles, kernel.support_factor());
  SparseRowBuilder first(particles.size(), particles.size()),
      second(particles.size(), particles.size());
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const Neighbourhood neighbourhood(i, particles, neighbours, kernel);
    Eigen::MatrixXd psi(3, neighbourhood.size());
    psi << neighbourhood.value.transpose(), neighbourhood.first_derivative.transpose(),
        neighbourhood.second_derivative.transpose();
    const Eigen::MatrixXd rows = solve_moment_system(neighbourhood, psi, {0, 1, 2}, false);
    add_row(first, neighbourhood, rows.row(1).transpose());
    add_row(second, neighbourhood, rows.row(2).transpose());
  }
  return make_operators(first, second);
}

namespace
{
class Fpm : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler&) override {}
  std::string operator_description() const override { return "FPM"; }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return fpm_operators(particles, kernel);
  }
};
} // namespace

SPHFEM_REGISTER_METHOD(Fpm,
                       "fpm",
                       "finite particle method of Liu, Xie and Liu: (A, A', A'') from a 3 x 3 "
                       "projection on (W, W', W'')")
} // namespace sphfem

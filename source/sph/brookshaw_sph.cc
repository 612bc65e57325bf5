#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/brookshaw_sph.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/particle_method.h>

namespace sphfem
{
ParticleOperators brookshaw_operators(const ParticleSet& particles, const Kernel& kernel)
{
  const NeighbourList neighbours(particles, kernel.support_factor());
  SparseRowBuilder first(particles.size(), particles.size()),
      second(particles.size(), particles.size());
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const Neighbourhood neighbourhood(i, particles, neighbours, kernel);
    add_row(first, neighbourhood, classical_first_derivative_row(neighbourhood));
    Eigen::VectorXd row(neighbourhood.size());
    row[0] = 0.0;
    for (unsigned int j = 1; j < neighbourhood.size(); ++j)
      row[j] =
          -2.0 * neighbourhood.first_derivative[j] / neighbourhood.r[j] * neighbourhood.volume[j];
    row[0] = -row.sum();
    add_row(second, neighbourhood, row);
  }
  return make_operators(first, second);
}

namespace
{
class BrookshawSph : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler&) override {}
  std::string operator_description() const override { return "Brookshaw SPH"; }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return brookshaw_operators(particles, kernel);
  }
};
} // namespace

SPHFEM_REGISTER_METHOD(BrookshawSph,
                       "sph-brookshaw",
                       "classical SPH D1 with the Brookshaw / Morris Laplacian for D2")
} // namespace sphfem

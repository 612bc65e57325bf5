#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/brookshaw_sph.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/particle_method.h>

namespace sphfem
{
ParticleOperators brookshaw_operators(const ParticleSet& particles, const Kernel& kernel)
{
  return assemble_rows(particles, kernel, [](const Neighbourhood& nb) {
    Eigen::VectorXd second(nb.size());
    second[0] = 0.0;
    for (unsigned int j = 1; j < nb.size(); ++j)
      second[j] = -2.0 * nb.first_derivative[j] / nb.r[j] * nb.volume[j];
    return OperatorRows{classical_first_derivative_row(nb), to_difference_form(second)};
  });
}

namespace
{
class BrookshawSph : public ParticleMethod
{
protected:
  std::string operator_description() const override { return "Brookshaw SPH"; }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return brookshaw_operators(particles, kernel);
  }
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(BrookshawSph,
                          "sph-brookshaw",
                          "classical SPH D1 with the Brookshaw / Morris Laplacian for D2")
} // namespace sphfem

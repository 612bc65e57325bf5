#include <sphfem/sph/particle_method.h>
#include <sphfem/sph/projection.h>

namespace sphfem
{
namespace
{
/// The seed's proposal as printed (eqs. 3.6-3.7): m = 2, projection on {W, W'}. Second
/// order at interior particles, first order at the boundary (formulas section 3).
class Mfpm : public ParticleMethod
{
protected:
  std::string operator_description() const override { return "MFPM {W, W'}"; }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return projection_operators(particles, kernel, {{0, 0}, {0, 1}});
  }
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(Mfpm,
                          "mfpm",
                          "the seed's projection of the second-order Taylor expansion on {W, W'} "
                          "(eqs. 3.6-3.7)")
} // namespace sphfem

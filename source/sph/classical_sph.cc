#include <sphfem/core/parameter_declaration.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
namespace
{
/// Difference form: coefficient w_j V_j of each neighbour, minus their sum for the particle.
Eigen::VectorXd difference_row(const Neighbourhood& neighbourhood, const Eigen::VectorXd& weight)
{
  Eigen::VectorXd row = weight.cwiseProduct(neighbourhood.volume);
  row[0] = 0.0;
  row[0] = -row.sum();
  return row;
}
} // namespace

Eigen::VectorXd classical_first_derivative_row(const Neighbourhood& neighbourhood)
{
  // The gradient of W_ij with respect to x_i is -W'_ij.
  return difference_row(neighbourhood, -neighbourhood.first_derivative);
}

ParticleOperators classical_sph_operators(const ParticleSet& particles,
                                          const Kernel& kernel,
                                          const ClassicalSecondDerivative second_derivative)
{
  const NeighbourList neighbours(particles, kernel.support_factor());
  SparseRowBuilder first(particles.size(), particles.size()),
      second(particles.size(), particles.size());
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const Neighbourhood neighbourhood(i, particles, neighbours, kernel);
    add_row(first, neighbourhood, classical_first_derivative_row(neighbourhood));
    if (second_derivative == ClassicalSecondDerivative::direct)
      add_row(second, neighbourhood,
              difference_row(neighbourhood, neighbourhood.second_derivative));
  }
  return second_derivative == ClassicalSecondDerivative::iterated ? make_iterated_operators(first)
                                                                  : make_operators(first, second);
}

namespace
{
class ClassicalSph : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
    declare_entry(prm, "Second derivative", "iterated",
                  dealii::Patterns::Selection("iterated|direct"),
                  "iterated: D2 = D1 D1 (seed eq. 3.3), which has a zero-energy 2-dx mode; direct: "
                  "A''_i = sum_j (A_j - A_i) W''_ij V_j.");
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler& prm) override
  {
    second_derivative = prm.get("Second derivative") == "direct"
                            ? ClassicalSecondDerivative::direct
                            : ClassicalSecondDerivative::iterated;
  }
  std::string operator_description() const override
  {
    return second_derivative == ClassicalSecondDerivative::direct
               ? "classical SPH (direct W'')"
               : "classical SPH (iterated D1 D1)";
  }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return classical_sph_operators(particles, kernel, second_derivative);
  }

private:
  ClassicalSecondDerivative second_derivative = ClassicalSecondDerivative::iterated;
};
} // namespace

SPHFEM_REGISTER_METHOD(ClassicalSph,
                       "sph-classical",
                       "classical SPH, difference-form D1 (seed eq. 3.2) and D2 = D1 D1 (eq. 3.3) "
                       "or the direct W'' form")
} // namespace sphfem

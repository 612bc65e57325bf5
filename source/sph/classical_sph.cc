#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/classical_sph.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
Eigen::VectorXd classical_first_derivative_row(const Neighbourhood& neighbourhood)
{
  // The gradient of W_ij with respect to x_i is -W'_ij.
  return to_difference_form((-neighbourhood.first_derivative).cwiseProduct(neighbourhood.volume));
}

ParticleOperators classical_sph_operators(const ParticleSet& particles,
                                          const Kernel& kernel,
                                          const ClassicalSecondDerivative second_derivative)
{
  if (second_derivative == ClassicalSecondDerivative::iterated)
    return assemble_iterated(particles, kernel, classical_first_derivative_row);
  return assemble_rows(particles, kernel, [](const Neighbourhood& nb) {
    return OperatorRows{classical_first_derivative_row(nb),
                        to_difference_form(nb.second_derivative.cwiseProduct(nb.volume))};
  });
}

namespace
{
const SelectionTable<ClassicalSecondDerivative>& second_derivative_names()
{
  static const SelectionTable<ClassicalSecondDerivative> names{
      {"iterated", ClassicalSecondDerivative::iterated},
      {"direct", ClassicalSecondDerivative::direct}};
  return names;
}

class ClassicalSph : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
    declare_entry(prm, "Second derivative", "iterated", second_derivative_names().pattern(),
                  "iterated: D2 = D1 D1 (seed eq. 3.3), which has a zero-energy 2-dx mode; direct: "
                  "A''_i = sum_j (A_j - A_i) W''_ij V_j.");
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler& prm) override
  {
    second_derivative = second_derivative_names().value(prm.get("Second derivative"));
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

SPHFEM_REGISTER_METHOD_1D(
    ClassicalSph,
    "sph-classical",
    "classical SPH, difference-form D1 (seed eq. 3.2) and D2 = D1 D1 (eq. 3.3) "
    "or the direct W'' form")
} // namespace sphfem

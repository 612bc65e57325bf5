#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/cspm.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
ParticleOperators cspm_operators(const ParticleSet& particles,
                                 const Kernel& kernel,
                                 const CspmSecondDerivativeKernel second_derivative_kernel)
{
  return assemble_rows(particles, kernel, [second_derivative_kernel](const Neighbourhood& nb) {
    const Eigen::VectorXd& K =
        second_derivative_kernel == CspmSecondDerivativeKernel::W ? nb.value : nb.second_derivative;
    const Eigen::ArrayXd gradient_weight = nb.first_derivative.array() * nb.volume.array();
    const Eigen::ArrayXd weight = K.array() * nb.volume.array();

    const Eigen::VectorXd d1 =
        to_difference_form(gradient_weight / (nb.r.array() * gradient_weight).sum());
    const Eigen::VectorXd difference = to_difference_form(weight);
    const double first_moment = (nb.r.array() * weight).sum();
    const double second_moment = (nb.r.array().square() * weight).sum();
    return OperatorRows{d1, (difference - first_moment * d1) / (0.5 * second_moment)};
  });
}

namespace
{
const SelectionTable<CspmSecondDerivativeKernel>& kernel_names_of_second_derivative()
{
  static const SelectionTable<CspmSecondDerivativeKernel> names{
      {"W", CspmSecondDerivativeKernel::W}, {"W''", CspmSecondDerivativeKernel::W_second}};
  return names;
}

class Cspm : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
    declare_entry(prm, "Second derivative kernel", "W",
                  kernel_names_of_second_derivative().pattern(),
                  "The function the second derivative is projected on: W (seed eq. 3.5) or W'' "
                  "(Chen and Beraun's paper).");
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler& prm) override
  {
    second_derivative_kernel =
        kernel_names_of_second_derivative().value(prm.get("Second derivative kernel"));
  }
  std::string operator_description() const override
  {
    return second_derivative_kernel == CspmSecondDerivativeKernel::W ? "CSPM (W)" : "CSPM (W'')";
  }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return cspm_operators(particles, kernel, second_derivative_kernel);
  }

private:
  CspmSecondDerivativeKernel second_derivative_kernel = CspmSecondDerivativeKernel::W;
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(
    Cspm,
    "cspm",
    "corrected SPH of Chen and Beraun (seed eqs. 3.4-3.5), first order at the "
    "boundary")
} // namespace sphfem

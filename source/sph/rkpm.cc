#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_method.h>
#include <sphfem/sph/projection.h>
#include <sphfem/sph/rkpm.h>

#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
ParticleOperators
rkpm_operators(const ParticleSet& particles, const Kernel& kernel, const unsigned int basis_degree)
{
  // Projecting the Taylor expansion (orders 0..n) on (r/h)^k W, k = 0..n, is the same
  // system as M^{-1} H W V with the factorials moved into the unknowns.
  std::vector<ProjectionFunction> basis;
  std::vector<unsigned int> orders;
  for (unsigned int k = 0; k <= basis_degree; ++k)
  {
    basis.push_back({k, 0, true});
    orders.push_back(k);
  }

  const auto rows_of = [basis, orders](const Neighbourhood& nb) {
    Eigen::MatrixXd psi(basis.size(), nb.size());
    for (unsigned int k = 0; k < basis.size(); ++k)
      psi.row(k) = basis[k].values(nb).transpose();
    return solve_moment_system(nb, psi, orders, false);
  };
  if (basis_degree < 2)
    return assemble_iterated(particles, kernel, [rows_of](const Neighbourhood& nb) {
      return Eigen::VectorXd(rows_of(nb).row(1).transpose());
    });
  return assemble_rows(particles, kernel, [rows_of](const Neighbourhood& nb) {
    const Eigen::MatrixXd rows = rows_of(nb);
    return OperatorRows{rows.row(1).transpose(), rows.row(2).transpose()};
  });
}

namespace
{
const SelectionTable<unsigned int>& basis_names()
{
  static const SelectionTable<unsigned int> names{{"linear", 1}, {"quadratic", 2}};
  return names;
}

class Rkpm : public ParticleMethod
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
    declare_entry(prm, "Basis", "quadratic", basis_names().pattern(),
                  "Polynomials the corrected kernel reproduces: linear (D2 = D1 D1) or quadratic "
                  "(D2 from the kernel).");
  }

protected:
  void parse_operator_parameters(dealii::ParameterHandler& prm) override
  {
    basis_degree = basis_names().value(prm.get("Basis"));
  }
  std::string operator_description() const override
  {
    return basis_degree == 1 ? "RKPM (linear basis)" : "RKPM (quadratic basis)";
  }
  ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const override
  {
    return rkpm_operators(particles, kernel, basis_degree);
  }

private:
  unsigned int basis_degree = 2;
};
} // namespace

SPHFEM_REGISTER_METHOD_1D(Rkpm,
                          "rkpm",
                          "reproducing kernel particle method with a linear or quadratic basis, "
                          "derivatives by the derivative reproducing conditions")
} // namespace sphfem

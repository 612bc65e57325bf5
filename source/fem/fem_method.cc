#include <sphfem/core/method.h>
#include <sphfem/fem/finite_element_bar.h>

#include <sphfem/core/parameter_declaration.h>

#include <deal.II/base/parameter_handler.h>

namespace sphfem
{
namespace
{
/// The `fem` kind: FE_Q(p) Lagrange elements on a uniform or perturbed mesh.
class FemMethod : public Method
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Degree", "1", dealii::Patterns::Integer(1, 8),
                  "Polynomial degree p of FE_Q(p) (nodes at the Gauss-Lobatto points).");
    declare_entry(prm, "Mass matrix", "consistent",
                  dealii::Patterns::Selection("consistent|lumped"),
                  "consistent: exact Gauss quadrature (frequencies above exact); lumped: "
                  "Gauss-Lobatto quadrature at the nodes, a diagonal mass matrix "
                  "(frequencies below exact).");
    declare_entry(prm, "Number of elements", "100", dealii::Patterns::Integer(1),
                  "Elements along the bar; a fixed-fixed bar then has p times this minus 1 "
                  "modes.");
    declare_entry(prm, "Node perturbation", "0", dealii::Patterns::Double(0.0, 0.45),
                  "Move each interior node randomly by up to this fraction of the adjacent "
                  "element length (0: uniform mesh).");
    declare_entry(prm, "Random seed", "1", dealii::Patterns::Integer(0),
                  "Seed of the node perturbation, so that a perturbed mesh is reproducible.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    settings.degree = prm.get_integer("Degree");
    settings.mass_matrix =
        prm.get("Mass matrix") == "lumped" ? MassMatrix::lumped : MassMatrix::consistent;
    settings.n_elements = prm.get_integer("Number of elements");
    settings.node_perturbation = prm.get_double("Node perturbation");
    settings.random_seed = prm.get_integer("Random seed");
  }

  std::string description() const override
  {
    return "FE_Q(" + std::to_string(settings.degree) + "), " +
           (settings.mass_matrix == MassMatrix::lumped ? "lumped" : "consistent") + " mass, " +
           std::to_string(settings.n_elements) + " elements" +
           (settings.node_perturbation > 0.0 ? ", perturbed nodes" : "");
  }

  unsigned int resolution() const override { return settings.n_elements; }

  unsigned int polynomial_degree() const override { return settings.degree; }

  DiscreteProblem eigenproblem(const Bar& bar, const unsigned int intervals) const override
  {
    return FiniteElementBar(bar, at(intervals)).eigenproblem();
  }

  StaticSolution solve_static(const Bar& bar,
                              const StaticProblem& problem,
                              const unsigned int intervals) const override
  {
    return FiniteElementBar(bar, at(intervals)).solve_static(problem);
  }

  DerivativeSample derivatives(const Bar& bar,
                               const dealii::Function<1, double>& f,
                               const unsigned int intervals) const override
  {
    return FiniteElementBar(bar, at(intervals)).derivatives(f);
  }

private:
  FiniteElementSettings at(const unsigned int intervals) const
  {
    FiniteElementSettings resolved = settings;
    resolved.n_elements = intervals;
    return resolved;
  }

  FiniteElementSettings settings;
};
} // namespace

SPHFEM_REGISTER_METHOD(FemMethod,
                       "fem",
                       "Lagrange finite elements FE_Q(p) of deal.II, consistent or lumped mass")
} // namespace sphfem

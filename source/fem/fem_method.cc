#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/fem/finite_element_model.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>

namespace sphfem
{
namespace
{
/// The `fem` kind: FE_Q(p) Lagrange elements on the domain's mesh.
template <int dim>
class FemMethod : public Method<dim>, public InteriorSymbol<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Degree", "1", dealii::Patterns::Integer(1, 8),
                  "Polynomial degree p of FE_Q(p) (nodes at the Gauss-Lobatto points).");
    declare_entry(
        prm, "Mass matrix", "consistent", mass_matrix_names().pattern(),
        dim == 1 ? "consistent: exact Gauss quadrature (frequencies above exact); lumped: "
                   "Gauss-Lobatto quadrature at the nodes, a diagonal mass matrix (frequencies "
                   "below exact); spectral-element: Gauss-Lobatto quadrature for the stiffness "
                   "too, which in 1D integrates it exactly, so that it gives the lumped "
                   "matrices (the choices differ in 2D and 3D)."
                 : "consistent: Gauss quadrature for stiffness and mass (frequencies above "
                   "exact); lumped: Gauss-Lobatto quadrature at the nodes for the mass only, a "
                   "diagonal mass matrix, stiffness by Gauss (the usual engineering lumping); "
                   "spectral-element: Gauss-Lobatto quadrature for both (deal.II's step-48).");
    declare_entry(prm, "Number of elements", "100", dealii::Patterns::Integer(1),
                  dim == 1 ? "Elements along the bar; a fixed-fixed bar then has p times this "
                             "minus 1 modes."
                           : "Cells along each edge of a box (its first edge; the others get "
                             "cells of about the same length), along each side of the "
                             "L-shape's square (an even number). Not used for a ball.");
    if (dim > 1)
      declare_entry(prm, "Number of refinements", "3", dealii::Patterns::Integer(0, 10),
                    "Ball: global refinements of deal.II's coarse ball (5 cells in 2D, 7 in "
                    "3D). Not used for other shapes.");
    declare_entry(prm, "Node perturbation", "0", dealii::Patterns::Double(0.0, 0.45),
                  "Move each interior vertex randomly by up to this fraction of the adjacent "
                  "cell size (0: uniform mesh).");
    declare_entry(prm, "Random seed", "1", dealii::Patterns::Integer(0),
                  "Seed of the node perturbation, so that a perturbed mesh is reproducible.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    settings.degree = prm.get_integer("Degree");
    settings.mass_matrix = mass_matrix_names().value(prm.get("Mass matrix"));
    n_elements = prm.get_integer("Number of elements");
    if (dim > 1)
      n_refinements = prm.get_integer("Number of refinements");
    settings.node_perturbation = prm.get_double("Node perturbation");
    settings.random_seed = prm.get_integer("Random seed");
  }

  /// A solid's spectra about a pre-stress: the geometric stiffness joins the cell matrices.
  bool takes_prestress() const override { return true; }

  void check(const Domain<dim>& domain) const override
  {
    domain.check_resolution(resolution(domain), domain.resolution_is_refinement_level()
                                                    ? "Number of refinements"
                                                    : "Number of elements");
  }

  std::string description(const Domain<dim>& domain) const override
  {
    const unsigned int n = resolution(domain);
    const std::string cells = dim == 1                                  ? " elements"
                              : domain.resolution_is_refinement_level() ? " refinements"
                                                                        : " cells per edge";
    return "FE_Q(" + std::to_string(settings.degree) + "), " +
           mass_matrix_names().name(settings.mass_matrix) + " mass, " + std::to_string(n) + cells +
           (settings.node_perturbation > 0.0 ? ", perturbed nodes" : "");
  }

  unsigned int resolution(const Domain<dim>& domain) const override
  {
    return domain.resolution_is_refinement_level() ? n_refinements : n_elements;
  }

  unsigned int polynomial_degree() const override { return settings.degree; }

  DiscreteProblem<dim> eigenproblem(const Domain<dim>& domain,
                                    const unsigned int n,
                                    const bool with_strain = false) const override
  {
    return FiniteElementModel<dim>(domain, at(n)).eigenproblem(with_strain);
  }

  StaticSystem<dim> static_system(const Domain<dim>& domain,
                                  const StaticProblem<dim>& problem,
                                  const unsigned int n) const override
  {
    return FiniteElementModel<dim>(domain, at(n)).static_system(problem);
  }

  DerivativeSample<dim> derivatives(const Domain<dim>& domain,
                                    const dealii::Function<dim, double>& f,
                                    const unsigned int n) const override
  {
    return FiniteElementModel<dim>(domain, at(n), /*distributed=*/false).derivatives(f);
  }

  /// FE_Q(1) on a uniform mesh: the tensor sum of the 1D stiffness 2 - 2 cos(theta) and mass
  /// (2 + cos(theta)) / 3 (1 where lumped) symbols (formulas sections 6 and 8),
  /// lambda = sum_k K(theta_k) prod_(l != k) M_K(theta_l) / prod_l M(theta_l), M_K the mass
  /// factor of the stiffness (consistent with Gauss quadrature, 1 with Gauss-Lobatto).
  std::vector<double>
  interior_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx) const override
  {
    if (settings.degree != 1)
      throw InputError("FE_Q(" + std::to_string(settings.degree) + ") has " +
                       std::to_string(settings.degree) +
                       " branches on a uniform mesh, not one symbol: the dispersion study takes "
                       "FE_Q(1)");
    const auto consistent = [](const double theta) { return (2.0 + std::cos(theta)) / 3.0; };
    const bool lumped_mass = settings.mass_matrix != MassMatrix::consistent;
    const bool lumped_stiffness = settings.mass_matrix == MassMatrix::spectral_element;
    return tensor_product_symbol<dim>(
        k_dx, [](const double theta) { return 2.0 - 2.0 * std::cos(theta); },
        [&](const double theta) { return lumped_stiffness ? 1.0 : consistent(theta); },
        [&](const double theta) { return lumped_mass ? 1.0 : consistent(theta); });
  }

private:
  FiniteElementSettings at(const unsigned int n) const
  {
    FiniteElementSettings resolved = settings;
    resolved.resolution = n;
    return resolved;
  }

  FiniteElementSettings settings;
  unsigned int n_elements = 100;
  unsigned int n_refinements = 3;
};
} // namespace

SPHFEM_REGISTER_METHOD(FemMethod,
                       "fem",
                       "Lagrange finite elements FE_Q(p) of deal.II, consistent, lumped or "
                       "spectral-element mass")
} // namespace sphfem

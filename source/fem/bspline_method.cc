#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/fem/bspline_basis.h>
#include <sphfem/fem/spline_bar.h>
#include <sphfem/fem/spline_box.h>
#include <sphfem/fem/spline_eigenproblem.h>
#include <sphfem/fem/spline_space.h>

#include <deal.II/base/parameter_handler.h>

#include <cmath>
#include <string>

namespace sphfem
{
namespace
{
/// The `bspline` kind: B-splines of degree p and continuity C^k on a uniform open knot vector
/// (formulas section 11) on the bar, and their tensor products on boxes.
template <int dim>
class BsplineMethod : public Method<dim>, public InteriorSymbol<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_entry(prm, "Degree", "2", dealii::Patterns::Integer(1, 8), "Polynomial degree p.");
    declare_entry(prm, "Continuity", "-1", dealii::Patterns::Integer(-1, 7),
                  "k of C^k at the element boundaries, 0 to p - 1 (each interior knot repeated "
                  "p - k times); -1 means p - 1, the smooth splines of isogeometric analysis. "
                  "k = 0 spans the space of FE_Q(p).");
    declare_entry(prm, "Mass matrix", "consistent",
                  dealii::Patterns::Selection("consistent|lumped"),
                  "consistent: Gauss quadrature with p + 1 points (exact; frequencies above "
                  "exact); lumped: the B-splines' row sums int N_i dx on the diagonal (all "
                  "positive, since B-splines are; taken before a fixed end's function is "
                  "eliminated, and on a box their products), the explicit-dynamics choice.");
    declare_entry(prm, "Outlier removal", "false", dealii::Patterns::Bool(),
                  "true: the free-vibration problems impose, besides u = 0, the conditions every "
                  "exact mode satisfies at the ends: u'' = u'''' = ... = 0 at a fixed end, "
                  "u' = u''' = ... = 0 at a free end, all orders up to p - 1 (Hiemstra et al., "
                  "CMAME 2021), which removes the outlier frequencies at the top of the "
                  "spectrum. Smooth splines only (Continuity = p - 1). The static problem keeps "
                  "the full space: a loaded bar has u'' = -f / EA at its ends.");
    declare_entry(prm, "Number of elements", "100", dealii::Patterns::Integer(1),
                  dim == 1 ? "Elements (knot spans) along the bar; a fixed-fixed bar has (p + 1) "
                             "+ (n - 1) (p - k) - 2 unknowns, n + p - 2 for the smooth splines."
                           : "Elements along the first edge of the box; the other edges get "
                             "elements of about the same length, as FE_Q's cells.");
  }

  void parse_parameters(dealii::ParameterHandler& prm) override
  {
    degree = prm.get_integer("Degree");
    const int k = prm.get_integer("Continuity");
    if (k >= static_cast<int>(degree))
      throw InputError("entry 'Continuity' = " + std::to_string(k) +
                       ": splines of degree p = " + std::to_string(degree) +
                       " are at most C^(p-1), so the continuity goes from 0 to " +
                       std::to_string(degree - 1) + " (or -1 for p - 1)");
    continuity = k < 0 ? degree - 1 : k;
    lumped = prm.get("Mass matrix") == "lumped";
    remove_outliers = prm.get_bool("Outlier removal");
    if (remove_outliers && continuity + 1 != degree)
      throw InputError("entry 'Outlier removal' = true needs the smooth splines, 'Continuity' = " +
                       std::to_string(degree - 1) + " (or -1) for p = " + std::to_string(degree) +
                       ", not " + std::to_string(continuity));
    n_elements = prm.get_integer("Number of elements");
  }

  void check(const Domain<dim>& domain) const override
  {
    if (domain.shape != Shape::box)
      throw InputError("the bspline kind discretises the bar and boxes (tensor-product "
                       "splines), not this domain's shape");
    if (domain.n_components() > 1)
      throw InputError("the bspline kind discretises the scalar wave equation; with 'Equation "
                       "= " +
                       domain.equation->name() + "' use the fem kind");
    for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
      if (domain.condition(part) == BoundaryCondition::periodic)
        throw InputError("part '" + domain.boundary_part_name(part) +
                         "' of 'Domain/Boundary' is periodic, which the bspline kind does not "
                         "take (fixed or free faces only); use the fem kind");
    domain.check_resolution(n_elements, "Number of elements");
    check_resolution(domain, n_elements, "Number of elements");
  }

  void check_resolution(const Domain<dim>& domain,
                        const unsigned int n,
                        const std::string& entry) const override
  {
    try
    {
      for (unsigned int d = 0; d < dim; ++d)
        spline_space(domain, n, d);
    }
    catch (const InputError& error)
    {
      throw InputError("entry '" + entry + "' = " + std::to_string(n) + ": " + error.what());
    }
  }

  std::string description(const Domain<dim>& domain) const override
  {
    return "B-splines p = " + std::to_string(degree) + ", C^" + std::to_string(continuity) + ", " +
           (lumped ? "lumped" : "consistent") + " mass, " +
           (remove_outliers ? "outliers removed, " : "") + std::to_string(resolution(domain)) +
           (dim == 1 ? " elements" : " elements per edge");
  }

  unsigned int resolution(const Domain<dim>& /*domain*/) const override { return n_elements; }

  unsigned int polynomial_degree() const override { return degree; }

  DiscreteProblem<dim> eigenproblem(const Domain<dim>& domain,
                                    const unsigned int n,
                                    const bool with_strain = false) const override
  {
    std::vector<SplineSpace> spaces;
    for (unsigned int d = 0; d < dim; ++d)
      spaces.push_back(spline_space(domain, n, d));
    // With outlier removal a free face imposes du/dn = 0, which a traction would contradict: it
    // gets no load, and a study that needs one says so.
    std::vector<bool> loaded_parts;
    for (unsigned int part = 0; part < 2 * dim; ++part)
      loaded_parts.push_back(domain.condition(part) == BoundaryCondition::free && !remove_outliers);
    return spline_eigenproblem<dim>(spaces, lumped, loaded_parts, with_strain);
  }

  StaticSystem<dim> static_system(const Domain<dim>& domain,
                                  const StaticProblem<dim>& problem,
                                  const unsigned int n) const override
  {
    if constexpr (dim == 1)
      return spline_static_system(basis(domain, n, 0), domain, problem);
    else
      return spline_box_static_system<dim>(bases(domain, n), domain, problem);
  }

  DerivativeSample<dim> derivatives(const Domain<dim>& domain,
                                    const dealii::Function<dim, double>& f,
                                    const unsigned int n) const override
  {
    if constexpr (dim == 1)
      return spline_derivatives(basis(domain, n, 0), domain, f);
    else
      return spline_box_derivatives<dim>(bases(domain, n), domain, f);
  }

  /// The smooth splines' single branch: with the interior stencils' Fourier symbols
  /// K(theta) = K_0 + 2 sum_j K_j cos(j theta) and M(theta) likewise, lambda h^2 =
  /// sum_d K(theta_d) prod_(e != d) M(theta_e) / prod_e M_B(theta_e), M_B the mass used (formulas
  /// section 11); dx is the element length h.
  std::vector<double>
  interior_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx) const override
  {
    if (continuity + 1 != degree)
      throw InputError("C^" + std::to_string(continuity) + " splines of degree " +
                       std::to_string(degree) + " have " + std::to_string(degree - continuity) +
                       " branches on a uniform mesh, not one symbol: the dispersion study takes "
                       "the smooth splines, C^(p-1)");
    const SplineStencil consistent = interior_stencil(degree, false);
    const SplineStencil used = lumped ? interior_stencil(degree, true) : consistent;
    const auto symbol_of = [](const std::vector<double>& row) {
      return [row](const double theta) {
        double sum = row[0];
        for (unsigned int j = 1; j < row.size(); ++j)
          sum += 2.0 * row[j] * std::cos(j * theta);
        return sum;
      };
    };
    return tensor_product_symbol<dim>(k_dx, symbol_of(consistent.stiffness),
                                      symbol_of(consistent.mass), symbol_of(used.mass));
  }

private:
  /// Direction d's splines: elements of about the first edge's length, as FE_Q's cells.
  BsplineBasis basis(const Domain<dim>& domain, const unsigned int n, const unsigned int d) const
  {
    const unsigned int elements =
        std::max(1l, std::lround(n * domain.edge_lengths[d] / domain.edge_lengths[0]));
    return BsplineBasis(degree, continuity, elements, domain.edge_lengths[d]);
  }

  std::vector<BsplineBasis> bases(const Domain<dim>& domain, const unsigned int n) const
  {
    std::vector<BsplineBasis> all;
    for (unsigned int d = 0; d < dim; ++d)
      all.push_back(basis(domain, n, d));
    return all;
  }

  /// With the conditions of the faces normal to direction d, parts 2 d and 2 d + 1.
  SplineSpace
  spline_space(const Domain<dim>& domain, const unsigned int n, const unsigned int d) const
  {
    return SplineSpace(basis(domain, n, d), domain.condition(2 * d) == BoundaryCondition::fixed,
                       domain.condition(2 * d + 1) == BoundaryCondition::fixed, remove_outliers);
  }

  unsigned int degree = 2, continuity = 1, n_elements = 100;
  bool lumped = false, remove_outliers = false;
};

} // namespace

SPHFEM_REGISTER_METHOD(BsplineMethod,
                       "bspline",
                       "B-splines of degree p and continuity C^k on uniform open knots (the "
                       "smooth splines of isogeometric analysis by default), consistent or "
                       "row-sum lumped mass; on the bar, and their tensor products on boxes")
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/number_text.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/equations/elasticity_equation.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>

#include <array>
#include <cmath>
#include <sstream>
#include <utility>

namespace sphfem
{
namespace
{
const SelectionTable<PlaneState>& plane_state_names()
{
  static const SelectionTable<PlaneState> names{{"strain", PlaneState::strain},
                                                {"stress", PlaneState::stress}};
  return names;
}

/// The tensor indices (a, b) of Voigt component v of a symmetric dim x dim tensor: the
/// diagonal first, then xy (and yz, xz in 3D).
template <int dim>
std::pair<unsigned int, unsigned int> voigt_indices(const unsigned int v)
{
  if (v < dim)
    return {v, v};
  static const std::pair<unsigned int, unsigned int> shear[] = {{0, 1}, {1, 2}, {0, 2}};
  return shear[v - dim];
}
} // namespace

template <int dim>
void ElasticityEquation<dim>::declare_parameters(dealii::ParameterHandler& prm)
{
  declare_entry(prm, "Young's modulus", "1", PositiveDouble(),
                "E of the isotropic material; the density is Domain/Density.");
  declare_entry(prm, "Poisson's ratio", "0.3", dealii::Patterns::Double(),
                "nu, in (-1, 0.5): mu = E / (2 (1 + nu)), lambda = E nu / ((1 + nu)(1 - 2 "
                "nu)). nu = 0.5 is incompressible, which needs a mixed formulation.");
  declare_entry(prm, "Plane", "strain", plane_state_names().pattern(),
                "2D only: strain (a slice of a long body, eps_zz = 0) or stress (a thin plate, "
                "sigma_zz = 0, lambda replaced by 2 lambda mu / (lambda + 2 mu)).");
  declare_entry(prm, "Pre-stress", "", dealii::Patterns::List(dealii::Patterns::Double()),
                "sigma_0, a uniform Cauchy stress the vibrations are linearised about, as its "
                "components xx, yy, xy in 2D or xx, yy, zz, xy, yz, xz in 3D, in the units of "
                "'Young's modulus'; "
                "empty: none. The body is St Venant-Kirchhoff about that state (the Truesdell "
                "rate): rho omega^2 a = [mu |k|^2 I + (lambda + mu) k k^T + (k . sigma_0 . k) "
                "I] a for a plane wave (formulas section 12). A free face must carry no "
                "traction and a roller no tangential one. Spectra only, with the fem kind (its "
                "geometric stiffness) and the particle kinds' nested forms.");
}

template <int dim>
void ElasticityEquation<dim>::parse_parameters(dealii::ParameterHandler& prm)
{
  const PlaneState state = plane_state_names().value(prm.get("Plane"));
  if (dim != 2 && state == PlaneState::stress)
    throw InputError("entry 'Plane' = stress: plane stress is a 2D idealisation (a thin "
                     "plate); in " +
                     std::to_string(dim) + "D the body is the whole solid: remove the entry");
  try
  {
    set_material(prm.get_double("Young's modulus"), prm.get_double("Poisson's ratio"), state);
  }
  catch (const InputError& error)
  {
    throw InputError("entry 'Poisson's ratio' = " + prm.get("Poisson's ratio") + ": " +
                     error.what());
  }
  const std::vector<std::string> components =
      dealii::Utilities::split_string_list(prm.get("Pre-stress"));
  std::array<std::array<double, 3>, 3> stress{};
  if (!components.empty())
  {
    const unsigned int n_voigt = dim * (dim + 1) / 2;
    if (components.size() != n_voigt)
      throw InputError("entry 'Pre-stress' = " + prm.get("Pre-stress") + ": give the " +
                       std::to_string(n_voigt) + " components " +
                       (dim == 2 ? "xx, yy, xy" : "xx, yy, zz, xy, yz, xz") + " of sigma_0");
    for (unsigned int v = 0; v < n_voigt; ++v)
    {
      const auto [a, b] = voigt_indices<dim>(v);
      stress[a][b] = stress[b][a] = dealii::Utilities::string_to_double(components[v]);
    }
  }
  try
  {
    set_prestress(stress);
  }
  catch (const InputError& error)
  {
    throw InputError("entry 'Pre-stress' = " + prm.get("Pre-stress") + ": " + error.what());
  }
}

template <int dim>
void ElasticityEquation<dim>::set_prestress(const std::array<std::array<double, 3>, 3>& stress)
{
  // The shear waves of the pre-stressed continuum have rho omega^2 = mu |k|^2 + k . sigma_0 . k,
  // negative along a principal direction whose stress is below -mu.
  dealii::SymmetricTensor<2, dim> sigma;
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = a; b < dim; ++b)
      sigma[a][b] = stress[a][b];
  const auto principal = dealii::eigenvalues(sigma);
  const double lowest = principal[dim - 1];
  if (!(lowest > -shear_modulus))
    throw InputError("a principal stress of " + printed(lowest) +
                     " compresses beyond mu = " + printed(shear_modulus) +
                     ": the pre-stressed continuum buckles (rho omega^2 = mu |k|^2 + k . "
                     "sigma_0 . k < 0 along it)");
  initial_stress = {};
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = 0; b < dim; ++b)
      initial_stress[a][b] = stress[a][b];
}

template <int dim>
std::shared_ptr<const Equation<dim>>
ElasticityEquation<dim>::with_prestress(const std::array<std::array<double, 3>, 3>& stress) const
{
  auto copy = std::make_shared<ElasticityEquation<dim>>(*this);
  copy->set_prestress(stress);
  return copy;
}

template <int dim>
double ElasticityEquation<dim>::prestress(const unsigned int a, const unsigned int b) const
{
  return initial_stress[a][b] / shear_modulus;
}

template <int dim>
bool ElasticityEquation<dim>::prestressed() const
{
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = 0; b < dim; ++b)
      if (initial_stress[a][b] != 0.0)
        return true;
  return false;
}

template <int dim>
void ElasticityEquation<dim>::set_material(const double youngs_modulus,
                                           const double poissons_ratio,
                                           const PlaneState plane_state)
{
  if (poissons_ratio == 0.5)
    throw InputError("nu = 0.5 is incompressible: the displacement formulation locks (lambda "
                     "is infinite) and needs a mixed formulation with a pressure unknown; "
                     "give nu < 0.5");
  if (!(poissons_ratio > -1.0 && poissons_ratio < 0.5))
    throw InputError("a stable isotropic material has -1 < nu < 0.5");
  young = youngs_modulus;
  poisson = poissons_ratio;
  plane = plane_state;
  shear_modulus = young / (2.0 * (1.0 + poisson));
  first_lame = young * poisson / ((1.0 + poisson) * (1.0 - 2.0 * poisson));
  if (dim == 2 && plane == PlaneState::stress)
    first_lame = 2.0 * first_lame * shear_modulus / (first_lame + 2.0 * shear_modulus);
}

template <int dim>
std::string ElasticityEquation<dim>::component_name(const unsigned int component) const
{
  return std::string("u_") + "xyz"[component];
}

template <int dim>
void ElasticityEquation<dim>::check(const Domain<dim>& domain) const
{
  if (dim == 1)
    throw InputError("entry 'Equation' = elasticity: a 1D elastic body is the bar, which the "
                     "wave equation already is (EA u'' = rho_L u_tt): use 'set Equation = "
                     "wave' with subsection Bar");
  if (!prestressed())
    return;
  // The pre-stressed state must be an equilibrium: sigma_0 . n = 0 on a free face, normal on
  // a roller.
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
  {
    const BoundaryCondition condition = domain.condition(part);
    if (condition != BoundaryCondition::free && condition != BoundaryCondition::roller)
      continue;
    const std::string where = "part '" + domain.boundary_part_name(part) +
                              "' of 'Domain/Boundary' is " +
                              (condition == BoundaryCondition::free ? "free" : "a roller");
    if (domain.shape != Shape::box)
      throw InputError("entry 'Pre-stress': " + where +
                       ", and a pre-stress holds a curved "
                       "part only with a load; pre-stress a box");
    const unsigned int normal = part / 2;
    for (unsigned int m = 0; m < dim; ++m)
      if (initial_stress[m][normal] != 0.0 && (condition == BoundaryCondition::free || m != normal))
        throw InputError("entry 'Pre-stress': " + where + ", and sigma_0 pulls on it (sigma_" +
                         std::string(1, "xyz"[m]) + std::string(1, "xyz"[normal]) + " = " +
                         printed(initial_stress[m][normal]) +
                         "): the pre-stressed state would not be an equilibrium");
  }
}

template <int dim>
std::string ElasticityEquation<dim>::material_description(const Domain<dim>& domain) const
{
  const double c_s = this->reference_speed(domain);
  return "E = " + printed(young) + ", nu = " + printed(poisson) +
         ", rho = " + printed(domain.density) +
         (dim == 2 ? plane == PlaneState::strain ? ", plane strain" : ", plane stress" : "") +
         " (lambda = " + printed(first_lame) + ", mu = " + printed(shear_modulus) +
         ", c_P = " + printed(speed_ratio() * c_s) + ", c_S = " + printed(c_s) + ")" +
         prestress_description();
}

template <int dim>
std::string ElasticityEquation<dim>::prestress_description() const
{
  if (!prestressed())
    return "";
  std::string text = ", pre-stress sigma_0 = (";
  const unsigned int n_voigt = dim * (dim + 1) / 2;
  for (unsigned int v = 0; v < n_voigt; ++v)
  {
    const auto [a, b] = voigt_indices<dim>(v);
    text += (v > 0 ? ", " : "") + printed(initial_stress[a][b]);
  }
  return text + (dim == 2 ? ") (xx, yy, xy)" : ") (xx, yy, zz, xy, yz, xz)");
}

template <int dim>
std::map<std::string, double> ElasticityEquation<dim>::expression_constants() const
{
  return {{"E", young}, {"nu", poisson}, {"lambda", first_lame}, {"mu", shear_modulus}};
}

template <int dim>
double ElasticityEquation<dim>::stiffness_coefficient(const unsigned int a,
                                                      const unsigned int j,
                                                      const unsigned int b,
                                                      const unsigned int l) const
{
  // C_ajbl / mu = (lambda / mu) delta_aj delta_bl + delta_ab delta_jl + delta_al delta_jb.
  return (a == j && b == l ? first_lame / shear_modulus : 0.0) + (a == b && j == l ? 1.0 : 0.0) +
         (a == l && j == b ? 1.0 : 0.0);
}

template <int dim>
std::vector<std::vector<double>>
ElasticityEquation<dim>::rigid_motions(const dealii::Point<dim>& x) const
{
  std::vector<std::vector<double>> motions;
  for (unsigned int d = 0; d < dim; ++d)
  {
    motions.emplace_back(dim, 0.0);
    motions.back()[d] = 1.0;
  }
  // The rotations w x x, one per pair of axes (one in 2D, three in 3D).
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = a + 1; b < dim; ++b)
    {
      motions.emplace_back(dim, 0.0);
      motions.back()[a] = -x[b];
      motions.back()[b] = x[a];
    }
  return motions;
}

template <int dim>
std::vector<std::string> ElasticityEquation<dim>::derived_quantity_names() const
{
  if (dim == 2)
    return {"sigma_xx", "sigma_yy", "sigma_xy", "sigma_zz", "von_mises"};
  return {"sigma_xx", "sigma_yy", "sigma_zz", "sigma_xy", "sigma_yz", "sigma_xz", "von_mises"};
}

template <int dim>
std::vector<double> ElasticityEquation<dim>::derived_quantities(
    const std::vector<dealii::Tensor<1, dim>>& gradient) const
{
  // sigma = lambda tr(eps) I + 2 mu eps, completed by the out-of-plane stress of plane strain
  // (nu (sigma_xx + sigma_yy), with the true lambda) or of plane stress (zero).
  double trace = 0.0;
  for (unsigned int d = 0; d < dim; ++d)
    trace += gradient[d][d];
  std::array<std::array<double, 3>, 3> sigma{};
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = 0; b < dim; ++b)
      sigma[a][b] =
          shear_modulus * (gradient[a][b] + gradient[b][a]) + (a == b ? first_lame * trace : 0.0);
  if (dim == 2 && plane == PlaneState::strain)
    sigma[2][2] = poisson * (sigma[0][0] + sigma[1][1]);
  const double von_mises = std::sqrt(
      0.5 * (std::pow(sigma[0][0] - sigma[1][1], 2) + std::pow(sigma[1][1] - sigma[2][2], 2) +
             std::pow(sigma[2][2] - sigma[0][0], 2)) +
      3.0 * (sigma[0][1] * sigma[0][1] + sigma[1][2] * sigma[1][2] + sigma[0][2] * sigma[0][2]));
  if (dim == 2)
    return {sigma[0][0], sigma[1][1], sigma[0][1], sigma[2][2], von_mises};
  return {sigma[0][0], sigma[1][1], sigma[2][2], sigma[0][1], sigma[1][2], sigma[0][2], von_mises};
}

template <int dim>
double ElasticityEquation<dim>::speed_ratio() const
{
  return std::sqrt((first_lame + 2.0 * shear_modulus) / shear_modulus);
}

template <int dim>
ExactSpectrum<dim> ElasticityEquation<dim>::exact_spectrum(const Domain<dim>& domain) const
{
  if (domain.shape == Shape::box)
  {
    std::array<bool, dim> periodic;
    bool separable = true;
    for (unsigned int d = 0; d < dim; ++d)
    {
      const BoundaryCondition lower = domain.conditions[2 * d],
                              upper = domain.conditions[2 * d + 1];
      periodic[d] = lower == BoundaryCondition::periodic;
      separable = separable && lower == upper &&
                  (lower == BoundaryCondition::roller || lower == BoundaryCondition::periodic);
    }
    // A diagonal pre-stress adds (k . sigma_0 . k) / mu to every mode of the box without
    // changing its shape; a shear pre-stress couples the roller modes.
    std::array<double, dim> normal_stress;
    bool diagonal = true;
    for (unsigned int a = 0; a < dim; ++a)
    {
      normal_stress[a] = prestress(a, a);
      for (unsigned int b = 0; b < dim; ++b)
        diagonal = diagonal && (a == b || initial_stress[a][b] == 0.0);
    }
    if (separable && diagonal)
      return ExactSpectrum<dim>::elastic_box(domain.edge_lengths, periodic, speed_ratio(),
                                             normal_stress);
    if (dim == 2 && !prestressed() && domain.conditions[0] == BoundaryCondition::periodic &&
        domain.conditions[2] == BoundaryCondition::free &&
        domain.conditions[3] == BoundaryCondition::free)
      return ExactSpectrum<dim>::lamb_strip(domain.edge_lengths[0], domain.edge_lengths[1],
                                            speed_ratio());
  }
  return ExactSpectrum<dim>::unknown(this->n_rigid_modes(domain));
}

template <int dim>
std::shared_ptr<const Equation<dim>>
make_elasticity(const double youngs_modulus, const double poissons_ratio, const PlaneState plane)
{
  auto equation = std::make_shared<ElasticityEquation<dim>>();
  equation->set_material(youngs_modulus, poissons_ratio, plane);
  return equation;
}

template class ElasticityEquation<1>;
template class ElasticityEquation<2>;
template class ElasticityEquation<3>;
template std::shared_ptr<const Equation<1>> make_elasticity<1>(double, double, PlaneState);
template std::shared_ptr<const Equation<2>> make_elasticity<2>(double, double, PlaneState);
template std::shared_ptr<const Equation<3>> make_elasticity<3>(double, double, PlaneState);

SPHFEM_REGISTER_EQUATION(ElasticityEquation,
                         "elasticity",
                         "linear isotropic elasticity rho u_tt = div sigma (2D plane strain or "
                         "plane stress, 3D); material in subsection 'Equation elasticity' and "
                         "Domain/Density")
} // namespace sphfem

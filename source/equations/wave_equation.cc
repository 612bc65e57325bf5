#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>

#include <sstream>

namespace sphfem
{
namespace
{
/// The scalar wave equation rho u_tt = T lap u (formulas section 8): a membrane of tension T,
/// in 1D the bar of axial stiffness EA and linear density rho_L; lambda = (omega / c)^2 with
/// c^2 = T / rho. Its material is Domain/Tension and Domain/Density (Bar/... in 1D).
template <int dim>
class WaveEquation : public Equation<dim>
{
public:
  static void declare_parameters(dealii::ParameterHandler&) {}

  std::string name() const override { return "wave"; }
  unsigned int n_components() const override { return 1; }
  std::string component_name(unsigned int) const override { return "u"; }

  void check(const Domain<dim>& domain) const override
  {
    for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
      if (domain.condition(part) == BoundaryCondition::roller)
        throw InputError("entry 'Domain/Boundary': part '" + domain.boundary_part_name(part) +
                         "' is a roller, which holds the normal component of a displacement; "
                         "the wave equation's field is a scalar: use fixed, free or periodic "
                         "(or 'set Equation = elasticity')");
  }

  double stiffness_scale(const Domain<dim>& domain) const override { return domain.tension; }

  std::string material_description(const Domain<dim>& domain) const override
  {
    std::ostringstream text;
    if (dim == 1)
      text << "EA = " << domain.tension << ", rho_L = " << domain.density;
    else
      text << "T = " << domain.tension << ", rho = " << domain.density;
    return text.str();
  }

  double stiffness_coefficient(const unsigned int,
                               const unsigned int j,
                               const unsigned int,
                               const unsigned int l) const override
  {
    return j == l ? 1.0 : 0.0;
  }

  std::vector<std::vector<double>> rigid_motions(const dealii::Point<dim>&) const override
  {
    return {{1.0}};
  }

  ExactSpectrum<dim> exact_spectrum(const Domain<dim>& domain) const override
  {
    switch (domain.shape)
    {
    case Shape::box:
    {
      std::array<std::array<BoundaryCondition, 2>, dim> faces;
      for (unsigned int d = 0; d < dim; ++d)
        faces[d] = {{domain.conditions[2 * d], domain.conditions[2 * d + 1]}};
      return ExactSpectrum<dim>::box(domain.edge_lengths, faces);
    }
    case Shape::ball:
      return ExactSpectrum<dim>::ball(domain.radius, domain.conditions[0]);
    case Shape::l_shape:
      if (dim == 2 && domain.conditions[0] == BoundaryCondition::fixed)
        return ExactSpectrum<dim>::l_shape(domain.size);
      break;
    }
    return ExactSpectrum<dim>::unknown(this->n_rigid_modes(domain));
  }
};
} // namespace

SPHFEM_REGISTER_EQUATION(WaveEquation,
                         "wave",
                         "the scalar wave equation rho u_tt = T lap u (a bar in 1D, a membrane "
                         "in 2D and 3D); material Domain/Tension and Domain/Density")
} // namespace sphfem

#pragma once

#include <sphfem/core/registry.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
template <int dim>
class Domain;
template <int dim>
class ExactSpectrum;

/// The equation of motion rho u_tt = div sigma(grad u) of the field the methods discretise: its
/// components, its material, the boundary conditions it takes, its stiffness form and its
/// exact references. Every method and study talks to it through this interface, so that
/// another equation is one file with one registration line (SPHFEM_REGISTER_EQUATION); its
/// entries live in `subsection Equation <name>`, chosen by `set Equation = <name>`.
///
/// Eigenvalues are lambda = (omega / c)^2 with the equation's reference speed c, and the
/// stiffness is taken over rho c^2 (`stiffness_scale`): the wave equation's T, elasticity's
/// shear modulus mu (c = c_S).
template <int dim>
class Equation
{
public:
  virtual ~Equation() = default;

  /// Reads the entries of `subsection Equation <name>` (the handler is inside it).
  virtual void parse_parameters(dealii::ParameterHandler& prm);

  /// The registered name.
  virtual std::string name() const = 0;

  /// 1 for a scalar field, dim for a displacement.
  virtual unsigned int n_components() const = 0;

  /// "u", or "u_x", "u_y", "u_z".
  virtual std::string component_name(unsigned int component) const = 0;

  /// InputError naming the entry for a domain the equation cannot take (a roller part of a
  /// scalar field, say).
  virtual void check(const Domain<dim>& domain) const = 0;

  /// rho c^2: the factor of the stiffness that the eigenproblem divides out.
  virtual double stiffness_scale(const Domain<dim>& domain) const = 0;

  /// c = sqrt(stiffness_scale / rho).
  double reference_speed(const Domain<dim>& domain) const;

  /// Constants of the material that expressions may use (elasticity: E, nu, lambda, mu).
  virtual std::map<std::string, double> expression_constants() const { return {}; }

  /// The speed of a plane wave whose displacement is along its direction, over the reference
  /// speed: 1 for the wave equation, c_P / c_S for elasticity.
  virtual double longitudinal_speed_ratio() const { return 1.0; }

  /// The material for the terminal and the summary, e.g. "T = 1, rho = 1".
  virtual std::string material_description(const Domain<dim>& domain) const = 0;

  /// The stiffness form over rho c^2: a(u, v) = int d_j v_a C(a, j, b, l) d_l u_b, so that the
  /// stress over rho c^2 is sigma_aj = sum_bl C(a, j, b, l) d_l u_b.
  virtual double
  stiffness_coefficient(unsigned int a, unsigned int j, unsigned int b, unsigned int l) const = 0;

  /// Whether the field is a displacement (elasticity, in any dimension) rather than a scalar.
  virtual bool is_displacement() const { return false; }

  /// The uniform stress sigma_0 the vibrations are linearised about, component (a, b), over
  /// rho c^2; zero for an unstressed body.
  virtual double prestress(unsigned int /*a*/, unsigned int /*b*/) const { return 0.0; }
  virtual bool prestressed() const { return false; }
  /// A copy of the equation pre-stressed by `stress` (absolute, components beyond dim
  /// ignored); InputError for an equation that has no stress.
  virtual std::shared_ptr<const Equation<dim>>
  with_prestress(const std::array<std::array<double, 3>, 3>& stress) const;

  /// Quantities derived from the field's gradient for output (elasticity: the stress
  /// components and von Mises' stress), their names, and their values at a point where
  /// gradient[c] is the gradient of component c. None for the wave equation.
  virtual std::vector<std::string> derived_quantity_names() const { return {}; }
  virtual std::vector<double>
  derived_quantities(const std::vector<dealii::Tensor<1, dim>>& /*gradient*/) const
  {
    return {};
  }

  /// A basis of the motions without strain, each as its n_components() values at x: the
  /// constant of a scalar field, translations and rotations of a solid.
  virtual std::vector<std::vector<double>> rigid_motions(const dealii::Point<dim>& x) const = 0;

  /// How many of the rigid motions the boundary parts of `domain` allow: those that vanish on
  /// its fixed parts, are tangential on its rollers and periodic across its periodic pairs.
  unsigned int n_rigid_modes(const Domain<dim>& domain) const;

  /// The exact spectrum of `domain` where a closed form is known; otherwise
  /// ExactSpectrum::unknown with the number of rigid modes.
  virtual ExactSpectrum<dim> exact_spectrum(const Domain<dim>& domain) const = 0;
};

template <int dim>
using EquationRegistry = Registry<Equation<dim>>;
extern template class Registry<Equation<1>>;
extern template class Registry<Equation<2>>;
extern template class Registry<Equation<3>>;

/// An equation of the registered `name` with its defaults (for programs and tests).
template <int dim>
std::shared_ptr<const Equation<dim>> create_equation(const std::string& name);
} // namespace sphfem

/// The line that makes an equation, a class template Plugin<dim>, selectable by
/// `set Equation = name` in every dimension.
#define SPHFEM_REGISTER_EQUATION(Plugin, name, description)                                        \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Equation<1>, Plugin<1>, Plugin##_1d, name, description)      \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Equation<2>, Plugin<2>, Plugin##_2d, name, description)      \
  SPHFEM_REGISTER_PLUGIN_IN(::sphfem::Equation<3>, Plugin<3>, Plugin##_3d, name, description)

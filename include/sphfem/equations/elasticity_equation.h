#pragma once

#include <sphfem/core/equation.h>

#include <array>

namespace sphfem
{
/// The idealisation of a 2D elastic body.
enum class PlaneState
{
  strain, ///< a slice of a long body: eps_zz = 0
  stress  ///< a thin plate: sigma_zz = 0
};

/// Linear isotropic elasticity, rho u_tt = div sigma, sigma = lambda tr(eps) I + 2 mu eps
/// (formulas section 12), in 2D (plane strain or plane stress) and 3D; lambda =
/// (omega / c_S)^2 with c_S^2 = mu / rho. The material is given as Young's modulus E and
/// Poisson's ratio nu; the density is Domain/Density.
template <int dim>
class ElasticityEquation : public Equation<dim>
{
public:
  /// E = 1, nu = 0.3, plane strain.
  ElasticityEquation() { set_material(1.0, 0.3, PlaneState::strain); }

  static void declare_parameters(dealii::ParameterHandler& prm);
  void parse_parameters(dealii::ParameterHandler& prm) override;

  /// E, nu and the plane state set directly (programs and tests); InputError for nu outside
  /// (-1, 0.5).
  void set_material(double youngs_modulus, double poissons_ratio, PlaneState plane);

  std::string name() const override { return "elasticity"; }
  unsigned int n_components() const override { return dim; }
  std::string component_name(unsigned int component) const override;
  void check(const Domain<dim>& domain) const override;
  double stiffness_scale(const Domain<dim>&) const override { return shear_modulus; }
  double longitudinal_speed_ratio() const override { return speed_ratio(); }
  std::string material_description(const Domain<dim>& domain) const override;
  std::map<std::string, double> expression_constants() const override;
  double stiffness_coefficient(unsigned int a,
                               unsigned int j,
                               unsigned int b,
                               unsigned int l) const override;
  std::vector<std::vector<double>> rigid_motions(const dealii::Point<dim>& x) const override;
  /// sigma_xx, sigma_yy, sigma_xy and sigma_zz (plane strain's, zero in plane stress) in 2D;
  /// the six components in 3D; and von Mises' equivalent stress.
  std::vector<std::string> derived_quantity_names() const override;
  std::vector<double>
  derived_quantities(const std::vector<dealii::Tensor<1, dim>>& gradient) const override;
  ExactSpectrum<dim> exact_spectrum(const Domain<dim>& domain) const override;
  bool is_displacement() const override { return true; }
  /// sigma_0 (a, b) / mu.
  double prestress(unsigned int a, unsigned int b) const override;
  bool prestressed() const override;
  std::shared_ptr<const Equation<dim>>
  with_prestress(const std::array<std::array<double, 3>, 3>& stress) const override;

  /// The uniform Cauchy stress sigma_0 the vibrations are linearised about (programs and
  /// tests): InputError where the pre-stressed continuum is unstable.
  void set_prestress(const std::array<std::array<double, 3>, 3>& stress);

  /// The Lame parameters of the model (lambda of plane stress where that is chosen).
  double lame_lambda() const { return first_lame; }
  double lame_mu() const { return shear_modulus; }
  /// c_P / c_S = sqrt((lambda + 2 mu) / mu).
  double speed_ratio() const;
  double youngs_modulus() const { return young; }
  double poissons_ratio() const { return poisson; }
  PlaneState plane_state() const { return plane; }

private:
  /// ", pre-stress sigma_0 = (...)" or "".
  std::string prestress_description() const;

  double young = 1.0;
  double poisson = 0.3;
  PlaneState plane = PlaneState::strain;
  double first_lame = 0.0, shear_modulus = 0.0;
  std::array<std::array<double, 3>, 3> initial_stress{};
};

/// An elasticity equation with the given material (programs and tests).
template <int dim>
std::shared_ptr<const Equation<dim>> make_elasticity(double youngs_modulus,
                                                     double poissons_ratio,
                                                     PlaneState plane = PlaneState::strain);
} // namespace sphfem

#pragma once

#include <functional>
#include <memory>
#include <string>

namespace dealii
{
template <int dim, typename Number>
class Function;
}

namespace sphfem
{
template <int dim>
class Domain;

/// `expression` as a function of x (and y, z in 2D and 3D), deal.II's FunctionParser in muparser
/// syntax, with the constants of Domain::expression_constants(); `n_components` expressions
/// separated by ';' for a vector (a gradient). Throws InputError naming `entry` if it does not
/// parse or is not finite inside the domain. A `time_dependent` expression also takes t, the
/// function's time (set_time()).
template <int dim>
std::unique_ptr<dealii::Function<dim, double>> parse_expression(const std::string& expression,
                                                                const Domain<dim>& domain,
                                                                const std::string& entry,
                                                                unsigned int n_components = 1,
                                                                bool time_dependent = false);

/// Throws InputError naming both entries unless `gradient` (dim components per component of f,
/// d f_a / d x_j at a dim + j) is the gradient of `f` (to a fourth-order central difference,
/// at Domain::sample_points()).
template <int dim>
void check_gradient(const dealii::Function<dim, double>& f,
                    const dealii::Function<dim, double>& gradient,
                    const Domain<dim>& domain,
                    const std::string& f_entry,
                    const std::string& gradient_entry);

/// Throws InputError naming both entries unless `load` is -div sigma of the gradient G
/// (`gradient`, laid out as check_gradient takes it), sigma_aj = scale sum_bl
/// coefficient(a, j, b, l) G_bl: the body force of the manufactured solution, checked like
/// check_gradient.
template <int dim>
void check_load(const dealii::Function<dim, double>& load,
                const dealii::Function<dim, double>& gradient,
                const std::function<double(unsigned int, unsigned int, unsigned int, unsigned int)>&
                    coefficient,
                double scale,
                const Domain<dim>& domain,
                const std::string& load_entry,
                const std::string& gradient_entry);

/// Throws InputError naming both entries unless `divergence` is the divergence of the vector
/// field `field` (dim components), checked like check_gradient.
template <int dim>
void check_divergence(const dealii::Function<dim, double>& field,
                      const dealii::Function<dim, double>& divergence,
                      const Domain<dim>& domain,
                      const std::string& field_entry,
                      const std::string& divergence_entry);
} // namespace sphfem

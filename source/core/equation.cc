#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/core/input_error.h>

#include <deal.II/base/exceptions.h>

#include <Eigen/Dense>

#include <cmath>

namespace sphfem
{
template <int dim>
void Equation<dim>::parse_parameters(dealii::ParameterHandler&)
{
}

template <int dim>
std::shared_ptr<const Equation<dim>>
Equation<dim>::with_prestress(const std::array<std::array<double, 3>, 3>&) const
{
  throw InputError("'Equation = " + name() + "' has a scalar field, which carries no stress");
}

template <int dim>
double Equation<dim>::reference_speed(const Domain<dim>& domain) const
{
  return std::sqrt(stiffness_scale(domain) / domain.density);
}

template <int dim>
unsigned int Equation<dim>::n_rigid_modes(const Domain<dim>& domain) const
{
  // One row per condition a boundary sample imposes on the coefficients of the rigid
  // motions; the motions the boundary allows are the null space.
  const unsigned int n_motions = rigid_motions(dealii::Point<dim>()).size();
  const unsigned int n = n_components();
  std::vector<std::vector<double>> rows;
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
  {
    const BoundaryCondition condition = domain.condition(part);
    if (condition == BoundaryCondition::free)
      continue;
    for (const auto& [x, normal] : domain.boundary_samples(part))
    {
      const auto at_x = rigid_motions(x);
      if (condition == BoundaryCondition::fixed)
        for (unsigned int c = 0; c < n; ++c)
        {
          rows.emplace_back(n_motions);
          for (unsigned int r = 0; r < n_motions; ++r)
            rows.back()[r] = at_x[r][c];
        }
      else if (condition == BoundaryCondition::roller)
      {
        rows.emplace_back(n_motions, 0.0);
        for (unsigned int r = 0; r < n_motions; ++r)
          for (unsigned int c = 0; c < n && c < dim; ++c)
            rows.back()[r] += at_x[r][c] * normal[c];
      }
      else if (part % 2 == 0) // periodic: the motion at x equals the motion at the opposite face
      {
        dealii::Point<dim> opposite = x;
        opposite[part / 2] += domain.edge_lengths[part / 2];
        const auto there = rigid_motions(opposite);
        for (unsigned int c = 0; c < n; ++c)
        {
          rows.emplace_back(n_motions);
          for (unsigned int r = 0; r < n_motions; ++r)
            rows.back()[r] = there[r][c] - at_x[r][c];
        }
      }
    }
  }
  if (rows.empty())
    return n_motions;
  Eigen::MatrixXd constraints(rows.size(), n_motions);
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (unsigned int r = 0; r < n_motions; ++r)
      constraints(i, r) = rows[i][r];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(constraints);
  svd.setThreshold(1e-10);
  return n_motions - svd.rank();
}

template <int dim>
std::shared_ptr<const Equation<dim>> create_equation(const std::string& name)
{
  const auto* entry = EquationRegistry<dim>::find(name);
  AssertThrow(entry != nullptr, dealii::ExcMessage("no equation is registered as '" + name + "'"));
  return entry->create();
}

template class Equation<1>;
template class Equation<2>;
template class Equation<3>;
template std::shared_ptr<const Equation<1>> create_equation<1>(const std::string&);
template std::shared_ptr<const Equation<2>> create_equation<2>(const std::string&);
template std::shared_ptr<const Equation<3>> create_equation<3>(const std::string&);
} // namespace sphfem

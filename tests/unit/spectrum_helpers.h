#pragma once

#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/solvers/sparse_direct_solver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace sphfem::testing
{
inline FiniteElementSettings
fe_settings(const unsigned int degree, const MassMatrix mass, const unsigned int n_elements)
{
  FiniteElementSettings settings;
  settings.degree = degree;
  settings.mass_matrix = mass;
  settings.resolution = n_elements;
  return settings;
}

inline FrequencyRatioSpectrum fem_spectrum(const Domain<1>& bar,
                                           const FiniteElementSettings& settings)
{
  return frequency_ratio_spectrum(
      bar.exact_spectrum(),
      compute_all_eigenvalues(FiniteElementModel<1>(bar, settings).eigenproblem()));
}

/// The real parts of every eigenvalue of FE on `domain`, increasing.
template <int dim>
std::vector<double> sorted_fe_eigenvalues(const Domain<dim>& domain,
                                          const FiniteElementSettings& settings)
{
  std::vector<double> values;
  for (const auto& lambda :
       compute_all_eigenvalues(FiniteElementModel<dim>(domain, settings).eigenproblem()))
    values.push_back(lambda.real());
  std::sort(values.begin(), values.end());
  return values;
}

/// The static problem solved with FE through the solver layer.
inline StaticSolution<1> fem_static(const Domain<1>& bar,
                                    const FiniteElementSettings& settings,
                                    const StaticProblem<1>& problem)
{
  const StaticSystem<1> system = FiniteElementModel<1>(bar, settings).static_system(problem);
  return system.evaluate(solve_sparse_direct(system.system, system.rhs));
}

/// The exact shape of mode n of a bar at x.
inline double exact_shape(const Domain<1>& bar, const unsigned int n, const double x)
{
  const ExactSpectrum<1>& exact = bar.exact_spectrum();
  if (n == 0)
    return exact.rigid_mode_shapes({dealii::Point<1>(x)})(0, 0);
  return exact.shapes(exact.lowest(n).back(), {dealii::Point<1>(x)})(0, 0);
}

/// Observed convergence rate between two resolutions n0 < n1 with errors e0, e1.
inline double observed_rate(const double e0, const double e1, const double n0, const double n1)
{
  return std::log(e0 / e1) / std::log(n1 / n0);
}
} // namespace sphfem::testing

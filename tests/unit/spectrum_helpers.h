#pragma once

#include <sphfem/core/bar.h>
#include <sphfem/fem/finite_element_bar.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/studies/frequency_ratio_spectrum.h>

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
  settings.n_elements = n_elements;
  return settings;
}

inline FrequencyRatioSpectrum fem_spectrum(const Bar& bar, const FiniteElementSettings& settings)
{
  return frequency_ratio_spectrum(
      bar, compute_all_eigenvalues(FiniteElementBar(bar, settings).eigenproblem()));
}

/// Observed convergence rate between two resolutions n0 < n1 with errors e0, e1.
inline double observed_rate(const double e0, const double e1, const double n0, const double n1)
{
  return std::log(e0 / e1) / std::log(n1 / n0);
}
} // namespace sphfem::testing

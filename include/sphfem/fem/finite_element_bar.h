#pragma once

#include <sphfem/core/bar.h>
#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/method.h>
#include <sphfem/core/static_problem.h>

#include <memory>

namespace dealii
{
template <int dim, typename Number>
class Function;
}

namespace sphfem
{
/// How the FEM mass matrix is integrated.
enum class MassMatrix
{
  consistent, ///< exact Gauss quadrature
  lumped      ///< Gauss-Lobatto quadrature at the support points: diagonal (spectral elements)
};

struct FiniteElementSettings
{
  unsigned int degree = 1;
  MassMatrix mass_matrix = MassMatrix::consistent;
  unsigned int n_elements = 100;
  /// Interior nodes moved by up to this fraction of the adjacent element length.
  double node_perturbation = 0.0;
  unsigned int random_seed = 1;
};

/// The bar discretised with deal.II: Triangulation<1> on [0, L], FE_Q(p) on Gauss-Lobatto
/// support points, stiffness and mass matrices, and the static problem.
class FiniteElementBar
{
public:
  FiniteElementBar(const Bar& bar, const FiniteElementSettings& settings);
  ~FiniteElementBar();

  /// Stiffness / EA and mass / rho_L on the DoFs that are not held by a fixed end.
  DiscreteProblem eigenproblem() const;

  /// -EA u'' = f, solved with UMFPACK; nodal max error over all support points and L2 error.
  StaticSolution solve_static(const StaticProblem& problem) const;

  /// The L2 projection P f, then the L2 projections of (P f)' and (P f)'' (the latter with
  /// the boundary terms of integration by parts), at the support points.
  DerivativeSample derivatives(const dealii::Function<1, double>& f) const;

  unsigned int n_dofs() const;

private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation;
};
} // namespace sphfem

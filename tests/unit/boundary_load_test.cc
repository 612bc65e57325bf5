#include "spectrum_helpers.h"

#include <sphfem/core/domain.h>
#include <sphfem/core/method.h>
#include <sphfem/fem/finite_element_model.h>
#include <sphfem/solvers/sparse_direct_solver.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
/// A box fixed at x = 0 and free elsewhere.
template <int dim>
Domain<dim> fixed_at_the_left()
{
  Domain<dim> box;
  for (auto& condition : box.conditions)
    condition = BoundaryCondition::free;
  box.conditions[0] = BoundaryCondition::fixed;
  return box;
}

/// With du/dn = g on the face x = 1 (part 1) and 0 on the other free faces, the static
/// solution of A u = g r_1 is u = g x: at the unknowns, the largest deviation over g.
template <int dim>
double deviation_from_uniform_strain(const DiscreteProblem<dim>& problem)
{
  const double g = 0.01;
  EXPECT_EQ(problem.boundary_load.size(), 2u * dim);
  EXPECT_EQ(problem.boundary_load[0].size(), 0u) << "a fixed part carries no load";
  dealii::Vector<double> b = problem.boundary_load[1];
  b *= g;
  const dealii::Vector<double> u = solve_sparse_direct(problem, b);
  double worst = 0.0;
  for (unsigned int i = 0; i < u.size(); ++i)
    worst = std::max(worst, std::abs(u[i] - g * problem.coordinates[i][0]) / g);
  return worst;
}

TEST(BoundaryLoad, ElementsReproduceAUniformStrainFromTheEndLoad)
{
  const Domain<1> bar = fixed_at_the_left<1>();
  for (const unsigned int p : {1u, 2u, 3u})
    for (const MassMatrix mass : {MassMatrix::consistent, MassMatrix::lumped})
    {
      const DiscreteProblem<1> problem =
          FiniteElementModel<1>(bar, testing::fe_settings(p, mass, 12)).eigenproblem();
      // In 1D the load of the end stress sits on the end node alone.
      EXPECT_EQ(problem.boundary_load[1].l1_norm(), 1.0);
      EXPECT_LT(deviation_from_uniform_strain(problem), 1e-12) << "FE_Q(" << p << ")";
    }
  for (const unsigned int p : {1u, 2u})
  {
    EXPECT_LT(deviation_from_uniform_strain(
                  FiniteElementModel<2>(fixed_at_the_left<2>(),
                                        testing::fe_settings(p, MassMatrix::consistent, 6))
                      .eigenproblem()),
              1e-12)
        << "2D FE_Q(" << p << ")";
  }
}

TEST(BoundaryLoad, LinearlyConsistentParticleKindsReproduceAUniformStrainFromTheEndLoad)
{
  // Every kind whose gradient and Laplacian are exact for linear fields at every particle, the
  // boundary included: the eliminated boundary rows take the data, and L_KB carries them in.
  for (const std::string kind : {"cspm", "fpm", "rkpm", "projection", "mfpm", "mfpm-corrected"})
  {
    EXPECT_LT(deviation_from_uniform_strain(
                  create_method<1>(kind)->eigenproblem(fixed_at_the_left<1>(), 20)),
              1e-10)
        << kind << " on the bar";
    EXPECT_LT(deviation_from_uniform_strain(
                  create_method<2>(kind)->eigenproblem(fixed_at_the_left<2>(), 10)),
              1e-10)
        << kind << " on the square";
  }
  // Mirror particles take Neumann data through their offsets: no load vector from them.
  const DiscreteProblem<1> mirrored = create_method<1>("cspm", {{"Boundary treatment", "mirror"}})
                                          ->eigenproblem(fixed_at_the_left<1>(), 20);
  EXPECT_EQ(mirrored.boundary_load[1].size(), 0u);
}
} // namespace
} // namespace sphfem

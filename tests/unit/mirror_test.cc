#include <sphfem/core/domain.h>
#include <sphfem/core/method.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/mirror_particles.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/dense_eigensolver.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/lac/vector.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

dealii::Vector<double> values_at(const ParticleSet<2>& particles,
                                 const std::function<double(const dealii::Point<2>&)>& f)
{
  dealii::Vector<double> values(particles.size());
  for (unsigned int j = 0; j < particles.size(); ++j)
    values[j] = f(particles.position[j]);
  return values;
}

TEST(MirrorExtension, GhostsAreTheReflectionsWithinTheLayer)
{
  ParticleSet<2> square = ParticleSet<2>::lattice({{1.0, 1.0}}, 11, false);
  square.set_smoothing_lengths(1.5);
  const MirrorExtension<2> mirror(square, {{1.0, 1.0}}, {{-1.0, -1.0, 1.0, 1.0}}, 0.25);
  // Two columns (x = 0.1, 0.2) of 11 particles per face, and 2 x 2 per corner; the particles
  // on a face are their own images.
  ASSERT_EQ(mirror.n_ghosts(), 4u * 22u + 4u * 4u);
  const ParticleSet<2>& extended = mirror.particles();
  EXPECT_EQ(std::count(extended.ghost.begin(), extended.ghost.end(), true), mirror.n_ghosts());
  for (unsigned int g = mirror.n_real(); g < extended.size(); ++g)
  {
    const dealii::Point<2>& x = extended.position[g];
    EXPECT_TRUE(x[0] < 0 || x[0] > 1 || x[1] < 0 || x[1] > 1) << x;
    EXPECT_GT(std::min({x[0], x[1], 1 - x[0], 1 - x[1]}), -0.25) << x;
    EXPECT_EQ(extended.faces[g], 0u);
    EXPECT_DOUBLE_EQ(extended.smoothing_length[g], 1.5 * 0.1);
  }
  // Fixed left and right faces, free bottom and top: a corner ghost carries the product.
  dealii::Vector<double> ones(mirror.n_real());
  ones = 1.0;
  const dealii::Vector<double> extended_ones = mirror.extend(ones);
  for (unsigned int g = mirror.n_real(); g < extended.size(); ++g)
  {
    const dealii::Point<2>& x = extended.position[g];
    const bool across_left_or_right = x[0] < 0 || x[0] > 1;
    EXPECT_EQ(extended_ones[g], across_left_or_right ? -1.0 : 1.0) << x;
  }
}

template <int dim>
dealii::Vector<double> field_at(const ParticleSet<dim>& particles,
                                const std::function<double(const dealii::Point<dim>&)>& f)
{
  dealii::Vector<double> values(particles.size());
  for (unsigned int j = 0; j < particles.size(); ++j)
    values[j] = f(particles.position[j]);
  return values;
}

/// The folded Laplacian of every kind against the operator of the extended set applied to a
/// field with the symmetry of the signs: odd across the fixed faces x_1 = 0, 1 and x_3 = 0, 1,
/// even across the free faces x_2 = 0, 1.
template <int dim>
void check_folding(const unsigned int intervals, const std::vector<std::string>& kinds)
{
  const std::function<double(const dealii::Point<dim>&)> field = [](const dealii::Point<dim>& x) {
    double value = std::sin(pi * x[0]) + 0.3 * std::sin(3 * pi * x[0]);
    if (dim > 1)
      value *= std::cos(2 * pi * x[1]);
    if (dim > 2)
      value *= std::sin(2 * pi * x[dim - 1]);
    return value;
  };
  Domain<dim> domain;
  std::array<double, 2 * dim> sign;
  domain.conditions.clear();
  for (unsigned int face = 0; face < 2 * dim; ++face)
  {
    const bool free = face / 2 == 1;
    domain.conditions.push_back(free ? BoundaryCondition::free : BoundaryCondition::fixed);
    sign[face] = free ? 1.0 : -1.0;
  }
  std::array<double, dim> edges;
  edges.fill(1.0);
  for (const std::string& kind : kinds)
  {
    const auto method = create_method<dim>(
        kind, {{"Smoothing length ratio", "1.5"}, {"Boundary treatment", "mirror"}});
    const auto& particle_method = dynamic_cast<const ParticleMethod<dim>&>(*method);
    const ParticleSet<dim> box = particle_method.particles(domain, intervals);
    const ParticleOperators<dim> folded = particle_method.operators(box, domain);

    const auto kernel = create_kernel("cubic-spline", dim);
    const MirrorExtension<dim> mirror(box, edges, sign,
                                      2 * kernel->support_factor() * 1.5 / intervals);
    const auto unfolded = create_method<dim>(kind, {{"Smoothing length ratio", "1.5"}});
    const ParticleOperators<dim> extended_operators =
        dynamic_cast<const ParticleMethod<dim>&>(*unfolded).operators(mirror.particles(), domain);
    dealii::Vector<double> expected(mirror.particles().size()), folded_result(box.size());
    extended_operators.laplacian.vmult(expected, field_at<dim>(mirror.particles(), field));
    folded.laplacian.vmult(folded_result, field_at<dim>(box, field));
    double largest = 0.0, difference = 0.0;
    for (unsigned int i = 0; i < box.size(); ++i)
    {
      largest = std::max(largest, std::abs(expected[i]));
      difference = std::max(difference, std::abs(expected[i] - folded_result[i]));
    }
    EXPECT_GT(mirror.n_ghosts(), 0u);
    EXPECT_LT(difference, 1e-12 * largest) << kind << " in " << dim << "D";
  }
}

// The folded operator applied to the particles' values is the operator of the extended set
// applied to the extended field, on the bar, the square and the cube (edges and corners by
// two and three reflections). Iterated classical SPH needs the ghosts' own rows.
TEST(MirrorExtension, FoldedOperatorIsTheOperatorOnTheExtendedField)
{
  check_folding<1>(40, {"sph-classical", "sph-brookshaw", "cspm", "fpm", "mfpm", "mfpm-corrected"});
  check_folding<2>(20, {"sph-classical", "sph-brookshaw", "cspm", "fpm", "mfpm"});
  check_folding<3>(8, {"sph-classical", "sph-brookshaw", "cspm", "mfpm"});
}

// A fold onto the pattern an earlier fold built is that fold, bit for bit, with other ghost
// signs too: the folded pattern depends on the extended operator's columns alone.
TEST(MirrorExtension, FoldOntoASharedPatternIsTheFold)
{
  const std::array<double, 2> edges{{1.0, 1.0}};
  const unsigned int intervals = 12;
  const auto method = create_method<2>("mfpm", {{"Smoothing length ratio", "1.5"}});
  const auto& kind = dynamic_cast<const ParticleMethod<2>&>(*method);
  const ParticleSet<2> box = kind.particles(Domain<2>(), intervals);
  const auto kernel = create_kernel("cubic-spline", 2);
  const std::array<double, 4> odd{{-1.0, -1.0, -1.0, -1.0}}, mixed{{-1.0, 1.0, 1.0, -1.0}};
  const MirrorExtension<2> mirror(box, edges, odd, 2 * kernel->support_factor() * 1.5 / intervals);
  const ParticleOperators<2> on_extension = kind.operators(mirror.particles(), Domain<2>());
  dealii::SparsityPattern shared;
  dealii::SparseMatrix<double> first;
  mirror.fold(on_extension.gradient[0], odd, shared, first);
  for (const auto& sign : {odd, mixed})
    for (unsigned int k = 0; k < 2; ++k)
    {
      dealii::SparsityPattern own;
      dealii::SparseMatrix<double> folded, onto;
      mirror.fold(on_extension.gradient[k], sign, own, folded);
      mirror.fold_onto(on_extension.gradient[k], sign, shared, onto);
      ASSERT_EQ(own.n_nonzero_elements(), shared.n_nonzero_elements());
      for (unsigned int i = 0; i < box.size(); ++i)
      {
        auto a = folded.begin(i), b = onto.begin(i);
        for (; a != folded.end(i); ++a, ++b)
        {
          ASSERT_EQ(a->column(), b->column());
          ASSERT_EQ(a->value(), b->value()) << "row " << i << " column " << a->column();
        }
        EXPECT_TRUE(b == onto.end(i));
      }
    }
}

// With Dirichlet data on x = 0 and x = 1 and Neumann data on y = 0 and y = 1, the offsets
// 2 g and 2 d g_n make the extension of a linear field exact at every ghost, corners included.
TEST(MirrorExtension, OffsetsExtendALinearFieldExactly)
{
  const auto u = [](const dealii::Point<2>& x) { return 0.7 + 1.3 * x[0] - 2.1 * x[1]; };
  const double gradient[2] = {1.3, -2.1};
  ParticleSet<2> box = ParticleSet<2>::lattice({{1.0, 0.5}}, 11, false);
  box.set_smoothing_lengths(2.0);
  const std::array<double, 2> edges{{1.0, 0.5}};
  const MirrorExtension<2> mirror(box, edges, {{-1.0, -1.0, 1.0, 1.0}}, 0.3);
  const dealii::Vector<double> offsets =
      mirror.ghost_offsets([&](const unsigned int face, const dealii::Point<2>& p) {
        const unsigned int k = face / 2;
        dealii::Point<2> foot = p;
        foot[k] = face % 2 == 0 ? 0.0 : edges[k];
        if (k == 0)
          return 2 * u(foot);
        return 2 * std::abs(p[k] - foot[k]) * (face % 2 == 0 ? -1.0 : 1.0) * gradient[k];
      });
  dealii::Vector<double> extended = mirror.extend(values_at(box, u));
  extended += offsets;
  for (unsigned int g = mirror.n_real(); g < mirror.particles().size(); ++g)
    EXPECT_NEAR(extended[g], u(mirror.particles().position[g]), 1e-14)
        << mirror.particles().position[g];
}
} // namespace
} // namespace sphfem

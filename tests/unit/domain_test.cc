#include <sphfem/core/domain.h>
#include <sphfem/core/exact_spectrum.h>

#include <sphfem/core/input_error.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>

#include <gtest/gtest.h>

#include <cmath>

namespace sphfem
{
namespace
{
const double pi = std::acos(-1.0);

Domain<1>
bar_with(const BoundaryCondition left, const BoundaryCondition right, const double length = 2.0)
{
  Domain<1> bar;
  bar.edge_lengths[0] = length;
  bar.tension = 8.0;
  bar.density = 2.0;
  bar.conditions[0] = left;
  bar.conditions[1] = right;
  return bar;
}

TEST(Bar, WaveSpeedIsSquareRootOfStiffnessOverDensity)
{
  EXPECT_DOUBLE_EQ(bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed).wave_speed(), 2.0);
}

TEST(Bar, FixedFixedWavenumbersAreMultiplesOfPiOverLength)
{
  const Domain<1> bar = bar_with(BoundaryCondition::fixed, BoundaryCondition::fixed);
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), n * pi / 2.0);
  EXPECT_FALSE(bar.has_rigid_mode());
}

TEST(Bar, OneFreeEndGivesOddMultiplesOfHalfPiOverLength)
{
  for (const auto& [left, right] : {std::pair{BoundaryCondition::fixed, BoundaryCondition::free},
                                    std::pair{BoundaryCondition::free, BoundaryCondition::fixed}})
  {
    const Domain<1> bar = bar_with(left, right);
    for (unsigned int n = 1; n < 6; ++n)
      EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), (2.0 * n - 1.0) * pi / 4.0);
    EXPECT_FALSE(bar.has_rigid_mode());
  }
}

TEST(Bar, FreeFreeHasRigidModeAndFixedFixedWavenumbers)
{
  const Domain<1> bar = bar_with(BoundaryCondition::free, BoundaryCondition::free);
  EXPECT_TRUE(bar.has_rigid_mode());
  for (unsigned int n = 1; n < 6; ++n)
    EXPECT_DOUBLE_EQ(bar.exact_spectrum().wavenumber(n), n * pi / 2.0);
  EXPECT_EQ(bar.boundary_description(), "free-free");
}
} // namespace
} // namespace sphfem

namespace sphfem
{
namespace
{
template <int dim>
Domain<dim> read_domain(const std::string& text)
{
  dealii::ParameterHandler prm;
  Domain<dim>::declare_parameters(prm);
  prm.parse_input_from_string(text);
  return Domain<dim>::from_parameters(prm);
}

template <int dim>
std::string refusal(const std::string& text)
{
  try
  {
    read_domain<dim>(text);
  }
  catch (const InputError& error)
  {
    return error.what();
  }
  return "accepted";
}

TEST(Domain, BoundaryPartsAreNamedOrAllTheSame)
{
  const auto square =
      read_domain<2>("subsection Domain\n set Boundary = left: free, top: free\nend");
  ASSERT_EQ(square.conditions.size(), 4u);
  EXPECT_EQ(square.conditions[0], BoundaryCondition::free);
  EXPECT_EQ(square.conditions[1], BoundaryCondition::fixed) << "parts not named are fixed";
  EXPECT_EQ(square.conditions[3], BoundaryCondition::free);
  EXPECT_EQ(square.boundary_description(), "left free, right fixed, bottom fixed, top free");
  const auto disc = read_domain<2>(
      "subsection Domain\n set Shape = ball\n set Radius = 2\n set Boundary = free\nend");
  EXPECT_EQ(disc.conditions, std::vector<BoundaryCondition>{BoundaryCondition::free});
  EXPECT_TRUE(disc.has_rigid_mode());
  EXPECT_DOUBLE_EQ(disc.characteristic_length(), 2.0);
}

TEST(Domain, InconsistentEntriesAreRefusedNamingTheEntry)
{
  EXPECT_NE(refusal<2>("subsection Domain\n set Boundary = lft: free\nend")
                .find("no part 'lft'; its parts are left, right, bottom, top"),
            std::string::npos);
  EXPECT_NE(refusal<2>("subsection Domain\n set Boundary = clamped\nend")
                .find("'clamped' is not allowed; allowed: fixed|free"),
            std::string::npos);
  EXPECT_NE(refusal<2>("subsection Domain\n set Shape = ball\n set Edge lengths = 2\nend")
                .find("'Domain/Edge lengths' = '2' applies to a box only"),
            std::string::npos);
  EXPECT_NE(refusal<3>("subsection Domain\n set Edge lengths = 1, 2\nend")
                .find("gives 2 lengths; give 3 or one"),
            std::string::npos);
  EXPECT_NE(refusal<1>("subsection Bar\n set Length = 2\nend\n"
                       "subsection Domain\n set Tension = 3\nend")
                .find("give it either in subsection 'Bar' or in subsection 'Domain'"),
            std::string::npos);
  // In 1D the domain's own entries describe the bar as well.
  const auto bar = read_domain<1>("subsection Domain\n set Edge lengths = 3\n"
                                  " set Boundary = right: free\nend");
  EXPECT_DOUBLE_EQ(bar.edge_lengths[0], 3.0);
  EXPECT_EQ(bar.boundary_description(), "fixed-free");
}

TEST(Domain, MeshesCoverTheShape)
{
  // The L-shape's mesh has area 3 a^2 and no cell in the removed quadrant x > 0, y < 0.
  Domain<2> l_shape;
  l_shape.shape = Shape::l_shape;
  l_shape.size = 0.5;
  l_shape.conditions = {BoundaryCondition::fixed};
  dealii::Triangulation<2> mesh;
  l_shape.make_mesh(mesh, 8);
  EXPECT_NEAR(dealii::GridTools::volume(mesh), 0.75, 1e-12);
  EXPECT_NEAR(l_shape.measure(), 0.75, 1e-12);
  for (const auto& cell : mesh.active_cell_iterators())
    EXPECT_TRUE(l_shape.contains(cell->center()));
  EXPECT_FALSE(l_shape.contains(dealii::Point<2>(0.25, -0.25)));
  EXPECT_THROW(l_shape.check_resolution(7, "Number of elements"), InputError);

  // The refined ball follows its spherical manifold: a mapping of degree 2 gives its volume.
  Domain<3> ball;
  ball.shape = Shape::ball;
  ball.conditions = {BoundaryCondition::fixed};
  dealii::Triangulation<3> sphere;
  ball.make_mesh(sphere, 2);
  EXPECT_NEAR(dealii::GridTools::volume(sphere, dealii::MappingQ<3>(2)) / ball.measure(), 1.0,
              1e-3);

  // A box gets cells of about equal length along every edge.
  Domain<2> rectangle;
  rectangle.edge_lengths = {{1.0, 2.5}};
  dealii::Triangulation<2> grid;
  rectangle.make_mesh(grid, 4);
  EXPECT_EQ(grid.n_active_cells(), 4u * 10u);
}
} // namespace
} // namespace sphfem

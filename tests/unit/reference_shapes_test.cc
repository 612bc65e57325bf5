#include <sphfem/studies/reference_shapes.h>

#include <gtest/gtest.h>

namespace sphfem
{
namespace
{
TEST(ReferenceShapes, EachPointTakesTheNearestNodeOfItsComponent)
{
  // Two components on the nodes (0, 0), (1, 0), (2, 0): mode 0 is 10 + the node's number on
  // component 0 and -1 on component 1; mode 1 twice that.
  std::vector<dealii::Point<2>> nodes;
  std::vector<unsigned int> components;
  std::vector<std::vector<double>> modes(2);
  for (unsigned int node = 0; node < 3; ++node)
    for (unsigned int component = 0; component < 2; ++component)
    {
      nodes.emplace_back(node, 0.0);
      components.push_back(component);
      const double value = component == 0 ? 10.0 + node : -1.0;
      modes[0].push_back(value);
      modes[1].push_back(2 * value);
    }
  const ReferenceShapes<2> shapes(nodes, components, modes);
  ASSERT_EQ(shapes.n_modes(), 2u);
  const Eigen::MatrixXd sampled =
      shapes.sampled({dealii::Point<2>(0.4, 0.3), dealii::Point<2>(1.6, -0.2),
                      dealii::Point<2>(1.6, -0.2), dealii::Point<2>(5.0, 0.0)},
                     {0, 0, 1, 2});
  EXPECT_EQ(sampled(0, 0), 10.0);
  EXPECT_EQ(sampled(1, 0), 12.0);
  EXPECT_EQ(sampled(1, 1), 24.0);
  EXPECT_EQ(sampled(2, 0), -1.0);
  // A component the reference has no unknown of.
  EXPECT_EQ(sampled(3, 0), 0.0);
  EXPECT_EQ(sampled(3, 1), 0.0);
}
} // namespace
} // namespace sphfem

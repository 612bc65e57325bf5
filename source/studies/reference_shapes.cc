#include <sphfem/studies/reference_shapes.h>

#include <deal.II/numerics/rtree.h>

#include <iterator>
#include <map>
#include <utility>

namespace sphfem
{
template <int dim>
struct ReferenceShapes<dim>::Search
{
  using Node = std::pair<dealii::Point<dim>, unsigned int>;
  std::map<unsigned int, dealii::RTree<Node>> of_component;
};

template <int dim>
ReferenceShapes<dim>::ReferenceShapes(const std::vector<dealii::Point<dim>>& coordinates,
                                      const std::vector<unsigned int>& components,
                                      std::vector<std::vector<double>> modes)
  : modes(std::move(modes))
  , search(std::make_unique<Search>())
{
  std::map<unsigned int, std::vector<typename Search::Node>> nodes;
  for (unsigned int i = 0; i < coordinates.size(); ++i)
    nodes[components.empty() ? 0 : components[i]].emplace_back(coordinates[i], i);
  for (const auto& [component, list] : nodes)
    search->of_component.emplace(component, dealii::pack_rtree(list));
}

template <int dim>
ReferenceShapes<dim>::ReferenceShapes(ReferenceShapes&&) noexcept = default;

template <int dim>
ReferenceShapes<dim>::~ReferenceShapes() = default;

template <int dim>
Eigen::MatrixXd ReferenceShapes<dim>::sampled(const std::vector<dealii::Point<dim>>& points,
                                              const std::vector<unsigned int>& components) const
{
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(points.size(), modes.size());
  std::vector<typename Search::Node> nearest;
  for (unsigned int i = 0; i < points.size(); ++i)
  {
    const auto tree = search->of_component.find(components.empty() ? 0 : components[i]);
    if (tree == search->of_component.end())
      continue;
    nearest.clear();
    tree->second.query(boost::geometry::index::nearest(points[i], 1), std::back_inserter(nearest));
    for (unsigned int m = 0; m < modes.size(); ++m)
      values(i, m) = modes[m][nearest.front().second];
  }
  return values;
}

template class ReferenceShapes<1>;
template class ReferenceShapes<2>;
template class ReferenceShapes<3>;
} // namespace sphfem

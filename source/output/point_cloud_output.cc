#include <sphfem/output/point_cloud_output.h>

#include <deal.II/base/data_out_base.h>

#include <algorithm>
#include <numeric>
#include <sstream>
#include <tuple>

namespace sphfem
{
namespace
{
template <int dim>
class PointCloudOutput : public FieldOutput<dim>
{
public:
  PointCloudOutput(std::vector<dealii::Point<dim>> positions,
                   std::vector<unsigned int> components,
                   const unsigned int n_components)
    : n_components(components.empty() ? 1 : n_components)
    , components(std::move(components))
  {
    if (this->components.empty())
    {
      points = std::move(positions);
      for (unsigned int i = 0; i < points.size(); ++i)
        point_of.push_back(i);
      return;
    }
    // The components at one point make one vertex, numbered in the order the points first
    // come. Equal points are neighbours once the unknowns are sorted by their coordinates; the
    // sort is stable, so each run of them starts with the point's first unknown.
    const unsigned int n = positions.size();
    const auto before = [&](const unsigned int a, const unsigned int b) {
      return std::lexicographical_compare(positions[a].begin_raw(), positions[a].end_raw(),
                                          positions[b].begin_raw(), positions[b].end_raw());
    };
    std::vector<unsigned int> order(n);
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), before);
    std::vector<unsigned int> first(n);
    for (unsigned int s = 0; s < n; ++s)
      first[order[s]] = s > 0 && !before(order[s - 1], order[s]) ? first[order[s - 1]] : order[s];
    std::vector<unsigned int> vertex(n);
    for (unsigned int i = 0; i < n; ++i)
    {
      if (first[i] == i)
      {
        vertex[i] = points.size();
        points.push_back(positions[i]);
      }
      point_of.push_back(vertex[first[i]]);
    }
  }

  std::vector<ResultFile> vtu(const std::string& name,
                              const std::vector<Field>& fields) const override
  {
    std::vector<dealii::DataOutBase::Patch<0, dim>> patches(points.size());
    for (unsigned int p = 0; p < points.size(); ++p)
    {
      patches[p].vertices[0] = points[p];
      patches[p].patch_index = p;
      patches[p].data.reinit(fields.size() * n_components, 1);
    }
    for (unsigned int f = 0; f < fields.size(); ++f)
      for (unsigned int i = 0; i < point_of.size(); ++i)
        patches[point_of[i]].data(f * n_components + (components.empty() ? 0 : components[i]), 0) =
            fields[f].values[i];
    std::vector<std::string> names;
    std::vector<std::tuple<unsigned int, unsigned int, std::string,
                           dealii::DataComponentInterpretation::DataComponentInterpretation>>
        vectors;
    for (unsigned int f = 0; f < fields.size(); ++f)
    {
      for (unsigned int c = 0; c < n_components; ++c)
        names.push_back(fields[f].name);
      if (n_components > 1)
        vectors.emplace_back(f * n_components, (f + 1) * n_components - 1, fields[f].name,
                             dealii::DataComponentInterpretation::component_is_part_of_vector);
    }
    // No date in the file: a rerun writes the same bytes.
    dealii::DataOutBase::VtkFlags flags;
    flags.print_date_and_time = false;
    std::ostringstream out;
    dealii::DataOutBase::write_vtu(patches, names, vectors, flags, out);
    return {{name + ".vtu", out.str()}};
  }

private:
  unsigned int n_components;
  std::vector<unsigned int> components;
  std::vector<dealii::Point<dim>> points;
  /// The vertex of each unknown.
  std::vector<unsigned int> point_of;
};
} // namespace

template <int dim>
std::shared_ptr<const FieldOutput<dim>>
make_point_cloud_output(std::vector<dealii::Point<dim>> positions,
                        std::vector<unsigned int> components,
                        const unsigned int n_components)
{
  return std::make_shared<const PointCloudOutput<dim>>(std::move(positions), std::move(components),
                                                       n_components);
}

template std::shared_ptr<const FieldOutput<1>>
make_point_cloud_output<1>(std::vector<dealii::Point<1>>, std::vector<unsigned int>, unsigned int);
template std::shared_ptr<const FieldOutput<2>>
make_point_cloud_output<2>(std::vector<dealii::Point<2>>, std::vector<unsigned int>, unsigned int);
template std::shared_ptr<const FieldOutput<3>>
make_point_cloud_output<3>(std::vector<dealii::Point<3>>, std::vector<unsigned int>, unsigned int);
} // namespace sphfem

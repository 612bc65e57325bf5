#include "transient_stations.h"

#include <sphfem/core/input_error.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <exception>

namespace sphfem
{
template <int dim>
std::vector<dealii::Point<dim>> parse_stations(const std::string& text, const Domain<dim>& domain)
{
  std::vector<dealii::Point<dim>> points;
  if (dealii::Utilities::trim(text).empty())
  {
    dealii::Point<dim> end;
    end[0] = domain.edge_lengths[0];
    for (unsigned int k = 1; k < dim; ++k)
      end[k] = 0.5 * domain.edge_lengths[k];
    points.push_back(end);
    end[0] = 0.0;
    points.push_back(end);
    return points;
  }
  for (const auto& station : dealii::Utilities::split_string_list(text, ';'))
  {
    std::vector<std::string> numbers;
    for (const auto& c : dealii::Utilities::split_string_list(station, ' '))
      if (!c.empty())
        numbers.push_back(c);
    dealii::Point<dim> point;
    bool valid = numbers.size() == dim;
    for (unsigned int k = 0; k < numbers.size() && valid; ++k)
      try
      {
        std::size_t used = 0;
        point[k] = std::stod(numbers[k], &used);
        valid = used == numbers[k].size();
      }
      catch (const std::exception&)
      {
        valid = false;
      }
    if (!valid)
      throw InputError("entry 'Stations': '" + station + "' is not a point of " +
                       std::to_string(dim) + " coordinates separated by spaces");
    if (!domain.contains(point))
      throw InputError("entry 'Stations': '" + station + "' lies outside the domain (" +
                       domain.description() + ")");
    points.push_back(point);
  }
  return points;
}

template <int dim>
unsigned int nearest_to_the_fixed_end(const std::vector<dealii::Point<dim>>& points)
{
  return std::min_element(points.begin(), points.end(),
                          [](const auto& a, const auto& b) { return a[0] < b[0]; }) -
         points.begin();
}

template <int dim>
void place_stations(const DiscreteProblem<dim>& problem,
                    const std::vector<dealii::Point<dim>>& points,
                    const unsigned int component,
                    TransientSetup<dim>& setup)
{
  const unsigned int n = problem.size();
  const auto nearest = [](const std::vector<dealii::Point<dim>>& candidates,
                          const dealii::Point<dim>& point) {
    unsigned int best = 0;
    for (unsigned int i = 0; i < candidates.size(); ++i)
      if (candidates[i].distance(point) < candidates[best].distance(point))
        best = i;
    return best;
  };
  const auto nearest_of_component = [&](const dealii::Point<dim>& point) {
    unsigned int best = n;
    for (unsigned int i = 0; i < n; ++i)
      if (problem.component(i) == component &&
          (best == n ||
           problem.coordinates[i].distance(point) < problem.coordinates[best].distance(point)))
        best = i;
    return best;
  };
  setup.overshoot_station = nearest_to_the_fixed_end(points);
  for (const auto& point : points)
  {
    if (problem.field_at)
    {
      setup.station_weights.push_back(problem.field_at(point));
      setup.station_points.push_back(point);
    }
    else
    {
      const unsigned int i = problem.n_components > 1 ? nearest_of_component(point)
                                                      : nearest(problem.coordinates, point);
      if (i == n)
        throw InputError("entry 'Station component': no unknown holds that component (the "
                         "boundary holds it everywhere)");
      setup.station_weights.push_back({{i, 1.0}});
      setup.station_points.push_back(problem.coordinates[i]);
    }
    setup.station_strain_point.push_back(nearest(problem.strain_points, point));
  }
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template std::vector<dealii::Point<dim>> parse_stations(const std::string&, const Domain<dim>&); \
  template unsigned int nearest_to_the_fixed_end(const std::vector<dealii::Point<dim>>&);          \
  template void place_stations(const DiscreteProblem<dim>&,                                        \
                               const std::vector<dealii::Point<dim>>&, unsigned int,               \
                               TransientSetup<dim>&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

#include <sphfem/fem/spline_box.h>
#include <sphfem/fem/spline_field_output.h>
#include <sphfem/output/point_cloud_output.h>

#include <array>

namespace sphfem
{
namespace
{
/// The nonzero (r, B_r) of one direction's space at each element corner along it.
std::vector<std::vector<std::pair<unsigned int, double>>> corner_values(const SplineSpace& space)
{
  const BsplineBasis& basis = space.basis;
  std::vector<std::vector<std::pair<unsigned int, double>>> values;
  for (const double x : basis.breakpoints())
    values.push_back(space.evaluate(basis.element_of(x), x, 0));
  return values;
}

std::vector<BsplineBasis> bases_of(const std::vector<SplineSpace>& spaces)
{
  std::vector<BsplineBasis> bases;
  for (const SplineSpace& space : spaces)
    bases.push_back(space.basis);
  return bases;
}

template <int dim>
class SplineFieldOutput : public FieldOutput<dim>
{
public:
  explicit SplineFieldOutput(std::vector<SplineSpace> spaces)
    : spaces(std::move(spaces))
    , points(make_point_cloud_output<dim>(element_corners<dim>(bases_of(this->spaces))))
  {
  }

  std::vector<ResultFile> vtu(const std::string& name,
                              const std::vector<Field>& fields) const override
  {
    std::vector<Field> at_corners;
    for (const Field& field : fields)
      at_corners.push_back(
          {field.name, spline_values_at_corners<dim>(spaces, field.values), field.caption});
    return points->vtu(name, at_corners);
  }

private:
  std::vector<SplineSpace> spaces;
  std::shared_ptr<const FieldOutput<dim>> points;
};
} // namespace

template <int dim>
std::vector<double> spline_values_at_corners(const std::vector<SplineSpace>& spaces,
                                             const std::vector<double>& coefficients)
{
  std::array<std::vector<std::vector<std::pair<unsigned int, double>>>, dim> along;
  std::array<unsigned int, dim> counts, sizes;
  unsigned int total = 1;
  for (unsigned int d = 0; d < dim; ++d)
  {
    along[d] = corner_values(spaces[d]);
    counts[d] = along[d].size();
    sizes[d] = spaces[d].size;
    total *= counts[d];
  }
  std::vector<double> values(total, 0.0);
  for (unsigned int k = 0; k < total; ++k)
  {
    std::array<unsigned int, dim> corner;
    for (unsigned int d = 0, rest = k; d < dim; rest /= counts[d], ++d)
      corner[d] = rest % counts[d];
    // The sum over every product of the directions' nonzero functions there; none at a
    // fixed end, where the field is zero.
    bool any = true;
    for (unsigned int d = 0; d < dim; ++d)
      any = any && !along[d][corner[d]].empty();
    if (!any)
      continue;
    std::array<std::size_t, dim> pick{};
    while (true)
    {
      unsigned int index = 0;
      double product = 1.0;
      for (int d = dim - 1; d >= 0; --d)
      {
        const auto& [r, value] = along[d][corner[d]][pick[d]];
        index = index * sizes[d] + r;
        product *= value;
      }
      values[k] += coefficients[index] * product;
      unsigned int d = 0;
      while (d < dim && ++pick[d] == along[d][corner[d]].size())
        pick[d++] = 0;
      if (d == dim)
        break;
    }
  }
  return values;
}

template <int dim>
std::shared_ptr<const FieldOutput<dim>> make_spline_field_output(std::vector<SplineSpace> spaces)
{
  return std::make_shared<const SplineFieldOutput<dim>>(std::move(spaces));
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template std::vector<double> spline_values_at_corners<dim>(const std::vector<SplineSpace>&,      \
                                                             const std::vector<double>&);          \
  template std::shared_ptr<const FieldOutput<dim>> make_spline_field_output<dim>(                  \
      std::vector<SplineSpace>);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem

#include <sphfem/particles/particle_field_output.h>

#include <deal.II/base/data_out_base.h>

#include <sstream>
#include <tuple>

namespace sphfem
{
namespace
{
template <int dim>
class ParticleFieldOutput : public FieldOutput<dim>
{
public:
  explicit ParticleFieldOutput(std::vector<dealii::Point<dim>> positions)
    : positions(std::move(positions))
  {
  }

  std::vector<ResultFile> vtu(const std::string& name,
                              const std::vector<Field>& fields) const override
  {
    std::vector<dealii::DataOutBase::Patch<0, dim>> patches(positions.size());
    for (unsigned int i = 0; i < positions.size(); ++i)
    {
      patches[i].vertices[0] = positions[i];
      patches[i].patch_index = i;
      patches[i].data.reinit(fields.size(), 1);
      for (unsigned int f = 0; f < fields.size(); ++f)
        patches[i].data(f, 0) = fields[f].values[i];
    }
    std::vector<std::string> names;
    for (const Field& field : fields)
      names.push_back(field.name);
    // No date in the file: a rerun writes the same bytes.
    dealii::DataOutBase::VtkFlags flags;
    flags.print_date_and_time = false;
    std::ostringstream out;
    dealii::DataOutBase::write_vtu(
        patches, names,
        std::vector<std::tuple<unsigned int, unsigned int, std::string,
                               dealii::DataComponentInterpretation::DataComponentInterpretation>>(),
        flags, out);
    return {{name + ".vtu", out.str()}};
  }

private:
  std::vector<dealii::Point<dim>> positions;
};
} // namespace

template <int dim>
std::shared_ptr<const FieldOutput<dim>>
make_particle_field_output(std::vector<dealii::Point<dim>> positions)
{
  return std::make_shared<const ParticleFieldOutput<dim>>(std::move(positions));
}

template std::shared_ptr<const FieldOutput<1>>
    make_particle_field_output<1>(std::vector<dealii::Point<1>>);
template std::shared_ptr<const FieldOutput<2>>
    make_particle_field_output<2>(std::vector<dealii::Point<2>>);
template std::shared_ptr<const FieldOutput<3>>
    make_particle_field_output<3>(std::vector<dealii::Point<3>>);
} // namespace sphfem

#include <sphfem/core/equation.h>
#include <sphfem/core/field_output.h>

#include "finite_element_model_implementation.h"

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <sstream>

namespace sphfem
{
namespace
{
/// The equation's quantities of the gradient of a field (elasticity: stresses and von
/// Mises), named after the field.
template <int dim>
class DerivedQuantities : public dealii::DataPostprocessor<dim>
{
public:
  DerivedQuantities(const Equation<dim>& equation, const std::string& field)
    : equation(equation)
  {
    for (const auto& name : equation.derived_quantity_names())
      names.push_back(field + "_" + name);
  }

  void evaluate_vector_field(const dealii::DataPostprocessorInputs::Vector<dim>& inputs,
                             std::vector<dealii::Vector<double>>& computed) const override
  {
    for (std::size_t q = 0; q < computed.size(); ++q)
    {
      const auto values = equation.derived_quantities(inputs.solution_gradients[q]);
      for (std::size_t k = 0; k < values.size(); ++k)
        computed[q][k] = values[k];
    }
  }

  std::vector<std::string> get_names() const override { return names; }
  dealii::UpdateFlags get_needed_update_flags() const override { return dealii::update_gradients; }

private:
  const Equation<dim>& equation;
  std::vector<std::string> names;
};

/// Fields at some DoFs of a finite element model, written by deal.II's DataOut: each one a
/// finite element function (zero at the DoFs it does not give, the fixed ones), a vector
/// field for a displacement (ParaView's Warp By Vector applies) with the equation's derived
/// quantities, on curved cells subdivided p times so that ParaView shows the element's
/// polynomial.
template <int dim>
class FiniteElementFieldOutput : public FieldOutput<dim>
{
public:
  using Model = typename FiniteElementModel<dim>::Implementation;

  FiniteElementFieldOutput(std::shared_ptr<const Model> model,
                           std::vector<dealii::types::global_dof_index> dof_of_unknown)
    : model(std::move(model))
    , dof_of_unknown(std::move(dof_of_unknown))
  {
  }

  std::vector<ResultFile> vtu(const std::string& name,
                              const std::vector<Field>& fields) const override
  {
    const Model& fem = *model;
    dealii::DataOut<dim> data_out;
    data_out.attach_dof_handler(fem.dof_handler);
    std::vector<dealii::Vector<double>> vectors(fields.size(),
                                                dealii::Vector<double>(fem.dof_handler.n_dofs()));
    std::vector<std::unique_ptr<DerivedQuantities<dim>>> derived;
    const bool vector_field = fem.n_components > 1;
    for (std::size_t f = 0; f < fields.size(); ++f)
    {
      for (std::size_t k = 0; k < dof_of_unknown.size(); ++k)
        vectors[f][dof_of_unknown[k]] = fields[f].values[k];
      if (!vector_field)
      {
        data_out.add_data_vector(vectors[f], fields[f].name);
        continue;
      }
      data_out.add_data_vector(
          vectors[f], std::vector<std::string>(fem.n_components, fields[f].name),
          dealii::DataOut<dim>::type_dof_data,
          std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
              fem.n_components, dealii::DataComponentInterpretation::component_is_part_of_vector));
      if (!fem.domain.equation->derived_quantity_names().empty())
      {
        derived.push_back(
            std::make_unique<DerivedQuantities<dim>>(*fem.domain.equation, fields[f].name));
        data_out.add_data_vector(vectors[f], *derived.back());
      }
    }
    data_out.build_patches(*fem.mapping, fem.settings.degree,
                           dealii::DataOut<dim>::curved_inner_cells);

    // No date in the file: a rerun writes the same bytes.
    dealii::DataOutBase::VtkFlags flags;
    flags.print_date_and_time = false;
    data_out.set_flags(flags);
    std::ostringstream piece;
    data_out.write_vtu(piece);
    if (!fem.distributed)
      return {{name + ".vtu", piece.str()}};

    // One piece per rank, gathered on rank 0, which writes them with the .pvtu record.
    const auto pieces = dealii::Utilities::MPI::gather(MPI_COMM_WORLD, piece.str(), 0);
    std::vector<ResultFile> files;
    std::vector<std::string> piece_names;
    for (std::size_t rank = 0; rank < pieces.size(); ++rank)
    {
      piece_names.push_back(name + "-" + std::to_string(rank) + ".vtu");
      files.push_back({piece_names.back(), pieces[rank]});
    }
    std::ostringstream record;
    data_out.write_pvtu_record(record, piece_names);
    files.push_back({name + ".pvtu", record.str()});
    return files;
  }

private:
  std::shared_ptr<const Model> model;
  std::vector<dealii::types::global_dof_index> dof_of_unknown;
};
} // namespace

template <int dim>
std::shared_ptr<const FieldOutput<dim>> make_finite_element_field_output(
    std::shared_ptr<const typename FiniteElementModel<dim>::Implementation> model,
    std::vector<dealii::types::global_dof_index> dof_of_unknown)
{
  return std::make_shared<const FiniteElementFieldOutput<dim>>(std::move(model),
                                                               std::move(dof_of_unknown));
}

template std::shared_ptr<const FieldOutput<1>> make_finite_element_field_output<1>(
    std::shared_ptr<const FiniteElementModel<1>::Implementation>,
    std::vector<dealii::types::global_dof_index>);
template std::shared_ptr<const FieldOutput<2>> make_finite_element_field_output<2>(
    std::shared_ptr<const FiniteElementModel<2>::Implementation>,
    std::vector<dealii::types::global_dof_index>);
template std::shared_ptr<const FieldOutput<3>> make_finite_element_field_output<3>(
    std::shared_ptr<const FiniteElementModel<3>::Implementation>,
    std::vector<dealii::types::global_dof_index>);
} // namespace sphfem

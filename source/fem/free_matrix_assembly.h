#pragma once

// The two passes over the cells that build the matrices on the free unknowns, whole on every
// rank or with their rows distributed; not a public header.

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>

#include "finite_element_assembly.h"
#include "finite_element_model_implementation.h"

#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <memory>

namespace sphfem
{
/// The mass a cell loop adds beside the stiffness: none (B is the identity), one on the
/// stiffness's pattern, or a diagonal one.
enum class MassPattern
{
  none,
  shared,
  diagonal
};

/// Assembles A (and B unless `mass` is none) of `pair` on the free unknowns of `elimination`:
/// one pass over the cells this rank owns makes the pattern from `cell_unknowns(cell)` (a
/// CellUnknowns), a second adds the entries by `add_cell(cell, A, B)`, then A is scaled by
/// `stiffness_factor`. A serial model gets deal.II's matrices, whole on every rank; a
/// distributed one Trilinos matrices, each rank owning the rows of its free unknowns.
template <int dim, class CellUnknownsOf, class AddCell>
void assemble_on_free_unknowns(
    const typename FiniteElementModel<dim>::Implementation& fem,
    const typename FiniteElementModel<dim>::Implementation::Elimination& elimination,
    const MassPattern mass,
    const double stiffness_factor,
    const CellUnknownsOf& cell_unknowns,
    const AddCell& add_cell,
    MatrixPair& pair)
{
  if (!fem.distributed)
  {
    dealii::DynamicSparsityPattern dsp(elimination.n_free);
    for (const auto& cell : fem.dof_handler.active_cell_iterators())
      add_cell_pattern(dsp, cell_unknowns(cell));
    pair.patterns = {std::make_shared<dealii::SparsityPattern>()};
    pair.patterns[0]->copy_from(dsp);
    if (mass == MassPattern::diagonal)
    {
      dealii::DynamicSparsityPattern diagonal_dsp(elimination.n_free);
      for (dealii::types::global_dof_index i = 0; i < elimination.n_free; ++i)
        diagonal_dsp.add(i, i);
      pair.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
      pair.patterns[1]->copy_from(diagonal_dsp);
    }
    else if (mass == MassPattern::shared)
      pair.patterns.push_back(pair.patterns[0]);
    pair.A.reinit(*pair.patterns[0]);
    if (mass != MassPattern::none)
      pair.B.reinit(*pair.patterns[1]);
    for (const auto& cell : fem.dof_handler.active_cell_iterators())
      add_cell(cell, pair.A, pair.B);
    if (stiffness_factor != 1.0)
      pair.A *= stiffness_factor;
    return;
  }

  auto matrices = std::make_shared<DistributedMatrixPair>();
  matrices->owned = elimination.owned_free;
  matrices->identity_mass = mass == MassPattern::none;
  dealii::TrilinosWrappers::SparsityPattern pattern(elimination.owned_free, elimination.owned_free,
                                                    elimination.relevant_free, MPI_COMM_WORLD),
      diagonal_only(elimination.owned_free, elimination.owned_free, elimination.relevant_free,
                    MPI_COMM_WORLD);
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      const CellUnknowns& unknowns = cell_unknowns(cell);
      add_cell_pattern(pattern, unknowns);
      if (mass == MassPattern::diagonal)
        for (const auto i : unknowns.numbers)
          diagonal_only.add(i, i);
    }
  pattern.compress();
  matrices->A.reinit(pattern);
  if (mass == MassPattern::diagonal)
  {
    diagonal_only.compress();
    matrices->B.reinit(diagonal_only);
  }
  else if (mass == MassPattern::shared)
    matrices->B.reinit(pattern);
  for (const auto& cell : fem.dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
      add_cell(cell, matrices->A, matrices->B);
  matrices->A.compress(dealii::VectorOperation::add);
  if (mass != MassPattern::none)
    matrices->B.compress(dealii::VectorOperation::add);
  if (stiffness_factor != 1.0)
    matrices->A *= stiffness_factor;
  pair.distributed = matrices;
}
} // namespace sphfem

#pragma once

// What the finite element assemblies share: a cell's DoFs in the free numbering, the cell
// matrices added into serial or distributed matrices, the cache of congruent cells and the
// element bound. Not a public header.

#include <deal.II/base/index_set.h>
#include <deal.II/base/types.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace sphfem
{
constexpr dealii::types::global_dof_index eliminated_dof = dealii::numbers::invalid_dof_index;

/// A value at a DoF, as MPI sends it (deal.II packs it with boost serialization).
template <typename Value>
struct AtDof
{
  dealii::types::global_dof_index dof;
  Value value;

  template <class Archive>
  void serialize(Archive& archive, const unsigned int)
  {
    archive& dof& value;
  }
};

/// The DoFs of one cell in the free numbering. Where every DoF is free or eliminated (the
/// plain case) they are the cell's free DoFs in increasing number with their places in the
/// cell, which matrices and patterns take fastest in that order; where some DoF is tied to
/// others, the free numbers the cell reaches in increasing order with the expansion C
/// (cell DoF i = sum_u C(i, u) unknown u), so that the cell adds C^T K_e C.
class CellUnknowns
{
public:
  /// The free number of each cell DoF (eliminated_dof for a held or tied one).
  std::vector<dealii::types::global_dof_index> free;
  /// The free numbers the cell adds to, increasing.
  std::vector<dealii::types::global_dof_index> numbers;
  /// Plain: the place in the cell of each of `numbers`.
  std::vector<unsigned int> local;
  bool tied = false;
  dealii::FullMatrix<double> expansion;

  template <class Elimination>
  void reinit(const std::vector<dealii::types::global_dof_index>& dofs,
              const Elimination& elimination,
              const dealii::IndexSet& relevant_dofs)
  {
    const unsigned int n = dofs.size();
    free.resize(n);
    tied = false;
    for (unsigned int i = 0; i < n; ++i)
    {
      free[i] = elimination.free(dofs[i], relevant_dofs);
      if (free[i] == eliminated_dof && !elimination.ties.empty() &&
          elimination.ties.count(relevant_dofs.index_within_set(dofs[i])) > 0)
        tied = true;
    }
    numbers.clear();
    local.clear();
    if (!tied)
    {
      for (unsigned int i = 0; i < n; ++i)
        if (free[i] != eliminated_dof)
          local.push_back(i);
      std::sort(local.begin(), local.end(),
                [&](const unsigned int a, const unsigned int b) { return free[a] < free[b]; });
      for (const unsigned int i : local)
        numbers.push_back(free[i]);
      return;
    }
    std::vector<std::vector<std::pair<dealii::types::global_dof_index, double>>> terms(n);
    for (unsigned int i = 0; i < n; ++i)
    {
      if (free[i] != eliminated_dof)
        terms[i] = {{free[i], 1.0}};
      else
      {
        const auto tie = elimination.ties.find(relevant_dofs.index_within_set(dofs[i]));
        if (tie != elimination.ties.end())
          terms[i] = tie->second;
      }
      for (const auto& term : terms[i])
        numbers.push_back(term.first);
    }
    std::sort(numbers.begin(), numbers.end());
    numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
    expansion.reinit(n, numbers.size());
    for (unsigned int i = 0; i < n; ++i)
      for (const auto& [number, weight] : terms[i])
        expansion(i, std::lower_bound(numbers.begin(), numbers.end(), number) - numbers.begin()) +=
            weight;
  }

  /// C^T M C of a cell matrix M (tied cells).
  dealii::FullMatrix<double> condensed(const dealii::FullMatrix<double>& cell_matrix) const
  {
    dealii::FullMatrix<double> product(numbers.size());
    product.triple_product(cell_matrix, expansion, expansion, true, false);
    return product;
  }

  /// C^T v of a cell vector v (tied cells).
  dealii::Vector<double> condensed(const dealii::Vector<double>& cell_vector) const
  {
    dealii::Vector<double> product(numbers.size());
    expansion.Tvmult(product, cell_vector);
    return product;
  }
};

/// The cell's entries of a sparsity pattern over the free unknowns, serial or distributed.
template <typename Pattern>
void add_cell_pattern(Pattern& pattern, const CellUnknowns& unknowns)
{
  for (const auto i : unknowns.numbers)
    pattern.add_entries(i, unknowns.numbers.begin(), unknowns.numbers.end(), true);
}

/// Adds the cell matrix into a matrix on the free unknowns, serial or distributed, a row at a
/// time (each entry receives the same sum as entry by entry); only the diagonal where
/// `diagonal_only` (a lumped mass, kept diagonal by the elimination).
template <typename Matrix>
void add_cell_matrix(Matrix& matrix,
                     const CellUnknowns& unknowns,
                     const dealii::FullMatrix<double>& cell_matrix,
                     const bool diagonal_only,
                     std::vector<double>& row_values)
{
  const std::size_t n = unknowns.numbers.size();
  row_values.resize(n);
  if (unknowns.tied)
  {
    const dealii::FullMatrix<double> product = unknowns.condensed(cell_matrix);
    for (std::size_t a = 0; a < n; ++a)
    {
      if (diagonal_only)
      {
        matrix.add(unknowns.numbers[a], unknowns.numbers[a], product(a, a));
        continue;
      }
      for (std::size_t b = 0; b < n; ++b)
        row_values[b] = product(a, b);
      matrix.add(unknowns.numbers[a], n, unknowns.numbers.data(), row_values.data(), false, true);
    }
    return;
  }
  for (std::size_t a = 0; a < n; ++a)
  {
    const unsigned int i = unknowns.local[a];
    if (diagonal_only)
    {
      matrix.add(unknowns.numbers[a], unknowns.numbers[a], cell_matrix(i, i));
      continue;
    }
    for (std::size_t b = 0; b < n; ++b)
      row_values[b] = cell_matrix(i, unknowns.local[b]);
    matrix.add(unknowns.numbers[a], n, unknowns.numbers.data(), row_values.data(), false, true);
  }
}

/// Adds a cell vector into a vector on the free unknowns.
inline void add_cell_vector(dealii::Vector<double>& vector,
                            const CellUnknowns& unknowns,
                            const dealii::Vector<double>& cell_vector)
{
  if (unknowns.tied)
  {
    const dealii::Vector<double> product = unknowns.condensed(cell_vector);
    for (std::size_t a = 0; a < unknowns.numbers.size(); ++a)
      vector[unknowns.numbers[a]] += product[a];
    return;
  }
  for (unsigned int i = 0; i < unknowns.free.size(); ++i)
    if (unknowns.free[i] != eliminated_dof)
      vector[unknowns.free[i]] += cell_vector[i];
}

/// The largest eigenvalue of K_e x = lambda M_e x, which bounds the global one from above
/// (Irons and Treharne 1971): the global Rayleigh quotient is a ratio of sums of element ones.
inline double element_eigenvalue_bound(const dealii::FullMatrix<double>& K,
                                       const dealii::FullMatrix<double>& M,
                                       const bool diagonal_mass)
{
  const unsigned int n = K.m();
  Eigen::MatrixXd k(n, n), m(n, n);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < n; ++j)
    {
      k(i, j) = K(i, j);
      m(i, j) = diagonal_mass && i != j ? 0.0 : M(i, j);
    }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(k, m,
                                                                         Eigen::EigenvaluesOnly);
  return solver.eigenvalues().maxCoeff();
}

/// What a cell contributes, by cell shape: on a uniform mesh every cell is a translate of
/// every other, so that the element bound (a small eigenproblem) is solved once, and in 2D and
/// 3D the cell matrices themselves are formed once. (A bar forms every cell's matrices, which
/// keeps its results bitwise those it has always had; a curved cell is never reused, and of a
/// perturbed mesh only the bounds are kept.)
template <int dim>
class CellCache
{
public:
  struct Entry
  {
    dealii::FullMatrix<double> stiffness, mass;
    double bound;
  };

  /// The cell's vertices relative to its first one, to 1e-12 of its diameter, and its size.
  using Shape = std::array<long long, ((1u << dim) - 1) * dim + 1>;

  template <typename Cell>
  static Shape shape_of(const Cell& cell)
  {
    Shape key;
    const double diameter = cell->diameter();
    const double scale = 1e12 / diameter;
    unsigned int k = 0;
    for (unsigned int v = 1; v < cell->n_vertices(); ++v)
      for (unsigned int d = 0; d < dim; ++d)
        key[k++] = std::llround((cell->vertex(v)[d] - cell->vertex(0)[d]) * scale);
    key[k] = std::llround(std::log(diameter) * 1e12);
    return key;
  }

  /// The entry of a cell of this shape, or null. A mesh's cells come in runs of one shape:
  /// the last one found is asked first.
  const Entry* find(const Shape& shape) const
  {
    if (last != nullptr && last->first == shape)
      return &last->second;
    const auto found = known.find(shape);
    if (found == known.end())
      return nullptr;
    last = &*found;
    return &found->second;
  }

  const Entry& insert(const Shape& shape, Entry entry)
  {
    auto& inserted = *known.insert_or_assign(shape, std::move(entry)).first;
    last = &inserted;
    return inserted.second;
  }

private:
  std::map<Shape, Entry> known;
  mutable const std::pair<const Shape, Entry>* last = nullptr;
};
} // namespace sphfem

#include "nested_stiffness.h"

#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace sphfem::elastic
{
template <int dim>
StrainColumns<dim> strain_columns(
    const std::array<std::array<const dealii::SparseMatrix<double>*, dim>, dim>& gradient,
    const std::vector<std::array<int, dim>>& unknown,
    const unsigned int n_unknowns)
{
  const unsigned int n = unknown.size();
  StrainColumns<dim> strain;
  strain.start.reserve(n + 1);
  strain.start.push_back(0);
  std::vector<int> slot_of(n_unknowns, -1);
  std::vector<unsigned int> order;
  std::vector<unsigned int> unknowns;
  std::vector<std::array<double, dim>> values;
  for (unsigned int p = 0; p < n; ++p)
  {
    unknowns.clear();
    values.clear();
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int l = 0; l < dim; ++l)
        for (auto entry = gradient[c][l]->begin(p); entry != gradient[c][l]->end(p); ++entry)
        {
          const int u = unknown[entry->column()][c];
          if (u < 0)
            continue;
          if (slot_of[u] < 0)
          {
            slot_of[u] = unknowns.size();
            unknowns.push_back(u);
            values.emplace_back();
            values.back().fill(0.0);
          }
          values[slot_of[u]][l] += entry->value();
        }
    order.resize(unknowns.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](const unsigned int a, const unsigned int b) {
      return unknowns[a] < unknowns[b];
    });
    for (const unsigned int k : order)
    {
      strain.unknown.push_back(unknowns[k]);
      strain.gradient.push_back(values[k]);
      slot_of[unknowns[k]] = -1;
    }
    strain.start.push_back(strain.unknown.size());
  }
  return strain;
}

template <int dim>
UpperRows nested_stiffness(const StrainColumns<dim>& strain,
                           const std::vector<unsigned int>& component,
                           const std::vector<double>& weight,
                           const Eigen::MatrixXd& C)
{
  const unsigned int n = strain.start.size() - 1;
  const unsigned int n_unknowns = component.size();
  // Where each unknown is a column of a particle's strain: (particle, column), in increasing
  // order of the particles.
  std::vector<unsigned int> first_use(n_unknowns + 1, 0);
  for (const unsigned int u : strain.unknown)
    ++first_use[u + 1];
  std::partial_sum(first_use.begin(), first_use.end(), first_use.begin());
  std::vector<std::pair<unsigned int, unsigned int>> uses(strain.unknown.size());
  {
    std::vector<unsigned int> next(first_use.begin(), first_use.end() - 1);
    for (unsigned int p = 0; p < n; ++p)
      for (unsigned int k = strain.start[p]; k < strain.start[p + 1]; ++k)
        uses[next[strain.unknown[k]]++] = {p, k};
  }
  std::array<std::array<double, dim * dim>, dim * dim> stiffness;
  for (unsigned int a = 0; a < dim * dim; ++a)
    for (unsigned int b = 0; b < dim * dim; ++b)
      stiffness[a][b] = C(a, b);

  // Row u accumulates sum_p w_p (C^T eps_p[u]) . eps_p[v] over the particles whose strain takes
  // u, for the columns v >= u of each, in a dense array marked by the row that last wrote it.
  constexpr unsigned int unmarked = std::numeric_limits<unsigned int>::max();
  std::vector<double> sum(n_unknowns);
  std::vector<unsigned int> row_of(n_unknowns, unmarked);
  std::vector<unsigned int> columns;
  UpperRows upper;
  upper.start.reserve(n_unknowns + 1);
  upper.start.push_back(0);
  for (unsigned int u = 0; u < n_unknowns; ++u)
  {
    columns.clear();
    const unsigned int cu = component[u];
    for (unsigned int use = first_use[u]; use < first_use[u + 1]; ++use)
    {
      const auto [p, k] = uses[use];
      // coefficient[c][m] = w_p sum_l eps_p[u]_l C(cu dim + l, c dim + m)
      std::array<std::array<double, dim>, dim> coefficient;
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int m = 0; m < dim; ++m)
        {
          double s = 0.0;
          for (unsigned int l = 0; l < dim; ++l)
            s += strain.gradient[k][l] * stiffness[cu * dim + l][c * dim + m];
          coefficient[c][m] = weight[p] * s;
        }
      // p's columns are increasing: from k on, v >= u.
      for (unsigned int t = k; t < strain.start[p + 1]; ++t)
      {
        const unsigned int v = strain.unknown[t];
        const std::array<double, dim>& to = coefficient[component[v]];
        double term = 0.0;
        for (unsigned int m = 0; m < dim; ++m)
          term += to[m] * strain.gradient[t][m];
        if (row_of[v] != u)
        {
          row_of[v] = u;
          sum[v] = term;
          columns.push_back(v);
        }
        else
          sum[v] += term;
      }
    }
    std::sort(columns.begin(), columns.end());
    for (const unsigned int v : columns)
    {
      upper.column.push_back(v);
      upper.value.push_back(sum[v]);
    }
    upper.start.push_back(upper.column.size());
  }
  return upper;
}

void symmetric_matrix(const UpperRows& upper,
                      dealii::SparsityPattern& pattern,
                      dealii::SparseMatrix<double>& matrix)
{
  const unsigned int n = upper.start.size() - 1;
  // Row v's entries left of the diagonal are the upper rows' (u, v), u < v, in increasing u.
  std::vector<unsigned int> lower_start(n + 1, 0);
  for (unsigned int u = 0; u < n; ++u)
    for (unsigned int k = upper.start[u]; k < upper.start[u + 1]; ++k)
      if (upper.column[k] != u)
        ++lower_start[upper.column[k] + 1];
  std::partial_sum(lower_start.begin(), lower_start.end(), lower_start.begin());
  std::vector<unsigned int> lower_column(lower_start.back());
  std::vector<double> lower_value(lower_start.back());
  {
    std::vector<unsigned int> next(lower_start.begin(), lower_start.end() - 1);
    for (unsigned int u = 0; u < n; ++u)
      for (unsigned int k = upper.start[u]; k < upper.start[u + 1]; ++k)
        if (const unsigned int v = upper.column[k]; v != u)
        {
          lower_column[next[v]] = u;
          lower_value[next[v]++] = upper.value[k];
        }
  }
  dealii::DynamicSparsityPattern sorted_rows(n, n);
  std::vector<unsigned int> row;
  for (unsigned int v = 0; v < n; ++v)
  {
    row.assign(lower_column.begin() + lower_start[v], lower_column.begin() + lower_start[v + 1]);
    row.insert(row.end(), upper.column.begin() + upper.start[v],
               upper.column.begin() + upper.start[v + 1]);
    sorted_rows.add_entries(v, row.begin(), row.end(), true);
  }
  // deal.II copies a pattern of sorted rows without sorting them again, and keeps the diagonal
  // first in each row, then the other columns in increasing order.
  pattern.copy_from(sorted_rows);
  matrix.reinit(pattern);
  for (unsigned int v = 0; v < n; ++v)
  {
    auto entry = matrix.begin(v);
    const bool has_diagonal =
        upper.start[v] < upper.start[v + 1] && upper.column[upper.start[v]] == v;
    if (has_diagonal)
      entry->value() = upper.value[upper.start[v]];
    ++entry;
    for (unsigned int k = lower_start[v]; k < lower_start[v + 1]; ++k, ++entry)
      entry->value() = lower_value[k];
    for (unsigned int k = upper.start[v] + (has_diagonal ? 1 : 0); k < upper.start[v + 1];
         ++k, ++entry)
      entry->value() = upper.value[k];
  }
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template StrainColumns<dim> strain_columns<dim>(                                                 \
      const std::array<std::array<const dealii::SparseMatrix<double>*, dim>, dim>&,                \
      const std::vector<std::array<int, dim>>&, unsigned int);                                     \
  template UpperRows nested_stiffness<dim>(const StrainColumns<dim>&,                              \
                                           const std::vector<unsigned int>&,                       \
                                           const std::vector<double>&, const Eigen::MatrixXd&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem::elastic

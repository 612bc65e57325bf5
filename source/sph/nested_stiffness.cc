#include "nested_stiffness.h"

#include <sphfem/core/sort_indices.h>

#include <cstdint>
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
  std::vector<std::uint64_t> marks;
  std::vector<unsigned int> unknowns;
  std::vector<typename StrainColumns<dim>::Column> values;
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
            values.push_back({static_cast<unsigned int>(u), c, {}});
          }
          values[slot_of[u]].gradient[l] += entry->value();
        }
    sort_distinct_indices(unknowns.data(), unknowns.data() + unknowns.size(), marks);
    for (const unsigned int u : unknowns)
    {
      strain.columns.push_back(values[slot_of[u]]);
      slot_of[u] = -1;
    }
    strain.start.push_back(strain.columns.size());
  }
  return strain;
}

namespace
{
/// The symmetric matrix whose rows on and above the diagonal are `upper`.
SortedRows mirrored(const SortedRows& upper)
{
  const unsigned int n = upper.n_rows();
  // Row v is the upper rows' (u, v), u < v, in increasing u, then its own upper row.
  std::vector<std::size_t> n_lower(n, 0);
  for (unsigned int u = 0; u < n; ++u)
    for (unsigned int k = upper.start[u]; k < upper.start[u + 1]; ++k)
      n_lower[upper.column[k]] += upper.column[k] != u;
  SortedRows rows;
  rows.n_columns = n;
  rows.start.resize(n + 1);
  for (unsigned int v = 0; v < n; ++v)
    rows.start[v + 1] = rows.start[v] + n_lower[v] + (upper.start[v + 1] - upper.start[v]);
  rows.column.resize(rows.start[n]);
  rows.value.resize(rows.start[n]);
  // Where the next entry left of the diagonal goes in each row.
  std::vector<std::size_t> next(rows.start.begin(), rows.start.end() - 1);
  for (unsigned int u = 0; u < n; ++u)
  {
    std::size_t own = rows.start[u] + n_lower[u];
    for (unsigned int k = upper.start[u]; k < upper.start[u + 1]; ++k)
    {
      const unsigned int v = upper.column[k];
      rows.column[own] = v;
      rows.value[own++] = upper.value[k];
      if (v != u)
      {
        rows.column[next[v]] = u;
        rows.value[next[v]++] = upper.value[k];
      }
    }
  }
  return rows;
}
} // namespace

template <int dim>
SortedRows nested_stiffness(const StrainColumns<dim>& strain,
                            const std::vector<unsigned int>& component,
                            const std::vector<double>& weight,
                            const Eigen::MatrixXd& C)
{
  const unsigned int n = strain.start.size() - 1;
  const unsigned int n_unknowns = component.size();
  // Where each unknown is a column of a particle's strain: (particle, column), in increasing
  // order of the particles.
  const auto& columns = strain.columns;
  std::vector<unsigned int> use_start(n_unknowns + 1, 0);
  for (const auto& column : columns)
    ++use_start[column.unknown + 1];
  std::partial_sum(use_start.begin(), use_start.end(), use_start.begin());
  std::vector<std::pair<unsigned int, unsigned int>> uses(columns.size());
  {
    std::vector<unsigned int> next(use_start.begin(), use_start.end() - 1);
    for (unsigned int p = 0; p < n; ++p)
      for (unsigned int k = strain.start[p]; k < strain.start[p + 1]; ++k)
        uses[next[columns[k].unknown]++] = {p, k};
  }
  std::array<std::array<double, dim * dim>, dim * dim> stiffness;
  for (unsigned int a = 0; a < dim * dim; ++a)
    for (unsigned int b = 0; b < dim * dim; ++b)
      stiffness[a][b] = C(a, b);
  const bool symmetric = C == C.transpose();

  // Row u accumulates sum_p w_p (C^T eps_p[u]) . eps_p[v] over the particles whose strain takes
  // u, for the columns v of each (v >= u where K is symmetric).
  RowAccumulator row(n_unknowns);
  SortedRows rows;
  rows.n_columns = n_unknowns;
  rows.start.reserve(n_unknowns + 1);
  for (unsigned int u = 0; u < n_unknowns; ++u)
  {
    const unsigned int cu = component[u];
    for (unsigned int use = use_start[u]; use < use_start[u + 1]; ++use)
    {
      const auto [p, k] = uses[use];
      // coefficient[c][m] = w_p sum_l eps_p[u]_l C(cu dim + l, c dim + m)
      std::array<std::array<double, dim>, dim> coefficient;
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int m = 0; m < dim; ++m)
        {
          double s = 0.0;
          for (unsigned int l = 0; l < dim; ++l)
            s += columns[k].gradient[l] * stiffness[cu * dim + l][c * dim + m];
          coefficient[c][m] = weight[p] * s;
        }
      // p's columns are increasing: from k on, v >= u.
      const auto* const end = columns.data() + strain.start[p + 1];
      for (const auto* column = columns.data() + (symmetric ? k : strain.start[p]); column != end;
           ++column)
      {
        const std::array<double, dim>& to = coefficient[column->component];
        double term = 0.0;
        for (unsigned int m = 0; m < dim; ++m)
          term += to[m] * column->gradient[m];
        row.add(column->unknown, term);
      }
    }
    row.end_row(rows);
  }
  if (symmetric)
    return mirrored(rows);
  return rows;
}

#define SPHFEM_INSTANTIATE(dim)                                                                    \
  template StrainColumns<dim> strain_columns<dim>(                                                 \
      const std::array<std::array<const dealii::SparseMatrix<double>*, dim>, dim>&,                \
      const std::vector<std::array<int, dim>>&, unsigned int);                                     \
  template SortedRows nested_stiffness<dim>(const StrainColumns<dim>&,                             \
                                            const std::vector<unsigned int>&,                      \
                                            const std::vector<double>&, const Eigen::MatrixXd&);
SPHFEM_INSTANTIATE(1)
SPHFEM_INSTANTIATE(2)
SPHFEM_INSTANTIATE(3)
#undef SPHFEM_INSTANTIATE
} // namespace sphfem::elastic

#pragma once

// The stiffness of the nested sum form, K = sum_p w_p eps_p^T C eps_p, built row by row from each
// particle's strain rows; not a public header.

#include <sphfem/core/sparse_row_builder.h>

#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>

#include <Eigen/Dense>

#include <array>
#include <vector>

namespace sphfem::elastic
{
/// The strain rows of every particle on the free unknowns. A displacement gradient du_c/dx_l at
/// particle p takes only the unknowns of component c, so each of p's columns k (an unknown, in
/// increasing order) carries dim numbers: eps_cl(p) = sum_k columns[k].gradient[l]
/// u_columns[k].unknown, c = columns[k].component. Particle p's columns are start[p] to
/// start[p + 1].
template <int dim>
struct StrainColumns
{
  struct Column
  {
    unsigned int unknown;
    unsigned int component;
    std::array<double, dim> gradient;
  };
  std::vector<unsigned int> start;
  std::vector<Column> columns;
};

/// The strain columns of particles 0 to n - 1 from gradient[c][l], the gradient operator along
/// x_l folded for component c, and unknown[i][c], the unknown of component c of particle i (-1
/// where it is held).
template <int dim>
StrainColumns<dim> strain_columns(
    const std::array<std::array<const dealii::SparseMatrix<double>*, dim>, dim>& gradient,
    const std::vector<std::array<int, dim>>& unknown,
    unsigned int n_unknowns);

/// K = sum_p weight[p] eps_p^T C eps_p, eps_p the strain rows `strain` holds (C on the strain
/// components c dim + l), component[u] the component of unknown u: row by row, each entry
/// summed over the particles in increasing order. With a symmetric C (every C but the
/// pre-stressed one of the updated-Lagrangian form) each entry is computed once, on or above
/// the diagonal, and mirrored, so that K is symmetric bit for bit.
template <int dim>
SortedRows nested_stiffness(const StrainColumns<dim>& strain,
                            const std::vector<unsigned int>& component,
                            const std::vector<double>& weight,
                            const Eigen::MatrixXd& C);
} // namespace sphfem::elastic

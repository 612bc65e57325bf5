#pragma once

#include <sphfem/core/sparse_row_builder.h>

#include <Eigen/Dense>

#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

namespace sphfem
{
class Kernel;
class NeighbourList;
struct ParticleSet;

/// The derivative operators of a particle method: (first A)_i ~ A'(x_i) and
/// (second A)_i ~ A''(x_i), one row per particle.
struct ParticleOperators
{
  std::vector<std::shared_ptr<dealii::SparsityPattern>> patterns;
  dealii::SparseMatrix<double> first;
  dealii::SparseMatrix<double> second;
};

/// What a particle sees of its neighbours (itself first): signed distances
/// r_j = x_j - x_i, volumes and kernel values with the particle's smoothing length.
/// `first_derivative` is W'_ij = d/dx W(x - x_i) at x = x_j (odd in r), as in formulas
/// section 1.
struct Neighbourhood
{
  unsigned int particle;
  double position;
  double h;
  std::vector<unsigned int> index;
  Eigen::VectorXd r, volume, value, first_derivative, second_derivative;

  Neighbourhood(unsigned int i,
                const ParticleSet& particles,
                const NeighbourList& neighbours,
                const Kernel& kernel);

  unsigned int size() const { return index.size(); }
};

/// The moment matrix of a particle is singular or too ill-conditioned to be solved.
class SingularMomentMatrix : public std::runtime_error
{
public:
  /// `n_neighbours` counts the other particles in the support.
  SingularMomentMatrix(unsigned int particle,
                       double position,
                       unsigned int n_neighbours,
                       double reciprocal_condition);

  unsigned int particle;
  double position;
  unsigned int n_neighbours;
  double reciprocal_condition;
};

/// Moment matrices whose estimated reciprocal condition number (1-norm, after scaling each
/// row to unit maximum and each unknown A^(p) by h^p) falls below this are refused.
constexpr double minimum_reciprocal_condition = 1e-8;

/// One particle's rows of a projection (moment) system, formulas section 3: with the values
/// psi(k, j) of the projection functions at the neighbours, solves for p in `orders`
///   sum_j w_j psi_k(r_j) V_j = sum_p [sum_j r_j^p / p! psi_k(r_j) V_j] A^(p)_i
/// where w_j = A_j - A_i (difference form, orders from 1) or w_j = A_j (orders from 0).
/// Returns C with A^(orders[k])_i = sum_j C(k, j) A_j over the neighbours; in difference
/// form the particle's own coefficient makes each row sum to zero. Throws
/// SingularMomentMatrix below minimum_reciprocal_condition.
Eigen::MatrixXd solve_moment_system(const Neighbourhood& neighbourhood,
                                    const Eigen::MatrixXd& psi,
                                    const std::vector<unsigned int>& orders,
                                    bool difference_form);

/// `weights` (one per neighbour, the particle itself first) in difference form: the
/// particle's own coefficient becomes minus the sum of the others, so that the row applied to
/// A is sum_j w_j (A_j - A_i) and differentiates a constant exactly to zero.
Eigen::VectorXd to_difference_form(Eigen::VectorXd weights);

/// The rows of D1 and D2 of one particle, one coefficient per neighbour.
struct OperatorRows
{
  Eigen::VectorXd first;
  Eigen::VectorXd second;
};

/// What distinguishes one particle kind from another: the rows of one particle from its
/// neighbourhood.
using RowsOfNeighbourhood = std::function<OperatorRows(const Neighbourhood&)>;

/// The one loop over the particles that every kind shares: the neighbour search, the
/// neighbourhood of each particle with its kernel values, `rows_of` it, and the sparse
/// assembly of D1 and D2.
ParticleOperators assemble_rows(const ParticleSet& particles,
                                const Kernel& kernel,
                                const RowsOfNeighbourhood& rows_of);

/// The same with D1 alone from `first_row_of`, and D2 = D1 D1, the iterated second derivative
/// of classical SPH (seed eq. 3.3).
ParticleOperators
assemble_iterated(const ParticleSet& particles,
                  const Kernel& kernel,
                  const std::function<Eigen::VectorXd(const Neighbourhood&)>& first_row_of);
} // namespace sphfem

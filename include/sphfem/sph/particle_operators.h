#pragma once

#include <sphfem/core/sparse_row_builder.h>

#include <Eigen/Dense>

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

/// Writes `coefficients` (one per neighbour) as row `neighbourhood.particle` of `builder`.
void add_row(SparseRowBuilder& builder,
             const Neighbourhood& neighbourhood,
             const Eigen::VectorXd& coefficients);

/// Builds the operators from row builders, owning their patterns.
ParticleOperators make_operators(SparseRowBuilder& first, SparseRowBuilder& second);

/// second = first * first: the iterated second derivative of classical SPH (seed eq. 3.3).
ParticleOperators make_iterated_operators(SparseRowBuilder& first);
} // namespace sphfem

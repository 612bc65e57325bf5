#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_operators.h>

#include <deal.II/lac/vector.h>

#include <cmath>
#include <sstream>

namespace sphfem
{
Neighbourhood::Neighbourhood(const unsigned int i,
                             const ParticleSet& particles,
                             const NeighbourList& neighbours,
                             const Kernel& kernel)
  : particle(i)
  , position(particles.position[i])
  , h(particles.smoothing_length[i])
  , index(neighbours.of(i))
{
  const unsigned int n = index.size();
  r.resize(n);
  volume.resize(n);
  value.resize(n);
  first_derivative.resize(n);
  second_derivative.resize(n);
  for (unsigned int j = 0; j < n; ++j)
  {
    r[j] = particles.position[index[j]] - position;
    volume[j] = particles.volume[index[j]];
    const double distance = std::abs(r[j]);
    value[j] = kernel.value(distance, h);
    first_derivative[j] = (r[j] < 0 ? -1.0 : 1.0) * kernel.first_derivative(distance, h);
    second_derivative[j] = kernel.second_derivative(distance, h);
  }
}

namespace
{
std::string singular_message(const unsigned int particle,
                             const double position,
                             const unsigned int n_neighbours,
                             const double rcond)
{
  std::ostringstream message;
  message << "particle " << particle << " at x = " << position << " with " << n_neighbours
          << " neighbours: moment matrix singular or ill-conditioned (estimated reciprocal "
             "condition number "
          << rcond << " < " << minimum_reciprocal_condition << ")";
  return message.str();
}
} // namespace

SingularMomentMatrix::SingularMomentMatrix(const unsigned int particle,
                                           const double position,
                                           const unsigned int n_neighbours,
                                           const double reciprocal_condition)
  : std::runtime_error(singular_message(particle, position, n_neighbours, reciprocal_condition))
  , particle(particle)
  , position(position)
  , n_neighbours(n_neighbours)
  , reciprocal_condition(reciprocal_condition)
{
}

Eigen::MatrixXd solve_moment_system(const Neighbourhood& neighbourhood,
                                    const Eigen::MatrixXd& psi,
                                    const std::vector<unsigned int>& orders,
                                    const bool difference_form)
{
  const unsigned int m = orders.size();
  const unsigned int n = neighbourhood.size();
  Assert(psi.rows() == m && psi.cols() == n, dealii::ExcDimensionMismatch(psi.rows(), m));

  // The unknowns are scaled to h^p A^(p), so that the moments are those of q = r / h.
  const Eigen::VectorXd q = neighbourhood.r / neighbourhood.h;
  Eigen::MatrixXd moments(m, m);
  for (unsigned int p = 0; p < m; ++p)
  {
    double factorial = 1.0;
    for (unsigned int f = 2; f <= orders[p]; ++f)
      factorial *= f;
    const Eigen::VectorXd taylor = q.array().pow(orders[p]) / factorial;
    moments.col(p) = psi * (taylor.array() * neighbourhood.volume.array()).matrix();
  }
  Eigen::MatrixXd weights = psi * neighbourhood.volume.asDiagonal();
  for (unsigned int k = 0; k < m; ++k)
  {
    const double row_scale = moments.row(k).cwiseAbs().maxCoeff();
    if (row_scale > 0.0)
    {
      moments.row(k) /= row_scale;
      weights.row(k) /= row_scale;
    }
  }

  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(moments);
  const double rcond = lu.rcond();
  if (!(rcond >= minimum_reciprocal_condition))
    throw SingularMomentMatrix(neighbourhood.particle, neighbourhood.position, n - 1, rcond);

  Eigen::MatrixXd coefficients = lu.solve(weights);
  for (unsigned int p = 0; p < m; ++p)
  {
    coefficients.row(p) /= std::pow(neighbourhood.h, orders[p]);
    if (difference_form)
    {
      // Neighbour 0 is the particle itself: sum_j C_j (A_j - A_i). (Summed along the row of
      // the matrix in place: the order of the sum is that of the results sphfem has always
      // given.)
      coefficients(p, 0) = 0.0;
      coefficients(p, 0) = -coefficients.row(p).sum();
    }
  }
  return coefficients;
}

Eigen::VectorXd to_difference_form(Eigen::VectorXd weights)
{
  // Neighbour 0 is the particle itself.
  weights[0] = 0.0;
  weights[0] = -weights.sum();
  return weights;
}

namespace
{
void add_row(SparseRowBuilder& builder,
             const Neighbourhood& neighbourhood,
             const Eigen::VectorXd& coefficients)
{
  for (unsigned int j = 0; j < neighbourhood.size(); ++j)
    builder.add(neighbourhood.particle, neighbourhood.index[j], coefficients[j]);
}

ParticleOperators with_patterns()
{
  ParticleOperators operators;
  operators.patterns = {std::make_shared<dealii::SparsityPattern>(),
                        std::make_shared<dealii::SparsityPattern>()};
  return operators;
}
} // namespace

ParticleOperators assemble_rows(const ParticleSet& particles,
                                const Kernel& kernel,
                                const RowsOfNeighbourhood& rows_of)
{
  const NeighbourList neighbours(particles, kernel.support_factor());
  SparseRowBuilder first(particles.size(), particles.size()),
      second(particles.size(), particles.size());
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const Neighbourhood neighbourhood(i, particles, neighbours, kernel);
    const OperatorRows rows = rows_of(neighbourhood);
    add_row(first, neighbourhood, rows.first);
    add_row(second, neighbourhood, rows.second);
  }
  ParticleOperators operators = with_patterns();
  first.build(*operators.patterns[0], operators.first);
  second.build(*operators.patterns[1], operators.second);
  return operators;
}

ParticleOperators
assemble_iterated(const ParticleSet& particles,
                  const Kernel& kernel,
                  const std::function<Eigen::VectorXd(const Neighbourhood&)>& first_row_of)
{
  const NeighbourList neighbours(particles, kernel.support_factor());
  SparseRowBuilder first(particles.size(), particles.size());
  for (unsigned int i = 0; i < particles.size(); ++i)
  {
    const Neighbourhood neighbourhood(i, particles, neighbours, kernel);
    add_row(first, neighbourhood, first_row_of(neighbourhood));
  }
  ParticleOperators operators = with_patterns();
  first.build(*operators.patterns[0], operators.first);
  // mmult rebuilds the pattern the product is initialised with.
  operators.patterns[1]->copy_from(*operators.patterns[0]);
  operators.second.reinit(*operators.patterns[1]);
  operators.first.mmult(operators.second, operators.first);
  return operators;
}
} // namespace sphfem

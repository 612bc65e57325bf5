#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/particles/mirror_particles.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_method.h>

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "elastic_components.h"
#include "mirror_signs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace sphfem
{
namespace
{
/// The position of the second derivative d^2 / dx_j dx_l in the order of n_symmetric().
template <int dim>
unsigned int symmetric_index(const unsigned int j, const unsigned int l)
{
  if (j == l)
    return j;
  const unsigned int low = std::min(j, l), high = std::max(j, l);
  unsigned int index = dim;
  for (unsigned int k = 0; k < low; ++k)
    index += dim - 1 - k;
  return index + high - low - 1;
}

/// The reciprocal condition number below which the traction rows are refused.
constexpr double minimum_traction_condition = 1e-12;

/// Sparse LU factors as Eigen's condition estimate (Hager and Higham's 1-norm estimate of the
/// inverse, which its dense LU uses) takes a decomposition: solves with the matrix and with its
/// transpose. Eigen 3.4's SparseLU gives its transpose only when not const.
class SparseLUSolves
{
public:
  using MatrixType = Eigen::MatrixXd;
  using Scalar = double;
  using RealScalar = double;

  explicit SparseLUSolves(Eigen::SparseLU<Eigen::SparseMatrix<double>>& lu)
    : lu(lu)
  {
  }
  Eigen::Index rows() const { return lu.rows(); }
  Eigen::Index cols() const { return lu.cols(); }
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return lu.solve(b); }

  struct Transposed
  {
    Eigen::SparseLU<Eigen::SparseMatrix<double>>& lu;
    Eigen::VectorXd solve(const Eigen::VectorXd& b) const { return lu.transpose().solve(b); }
  };
  Transposed adjoint() const { return {lu}; }

private:
  Eigen::SparseLU<Eigen::SparseMatrix<double>>& lu;
};
} // namespace

template <int dim>
DiscreteProblem<dim> ParticleMethod<dim>::direct_elastic_eigenproblem(const Domain<dim>& domain,
                                                                      const ParticleSet<dim>& set,
                                                                      const Assembled& assembly,
                                                                      const bool with_strain) const
{
  const unsigned int n = set.size();
  const Eigen::MatrixXd C = elastic::stiffness_matrix(*domain.equation);
  using Operators = std::vector<const dealii::SparseMatrix<double>*>;
  // The faces whose particles carry traction rows: the free ones, and the rollers the mirror
  // does not treat; periodic faces have images.
  const unsigned int mirrored = settings.boundary_treatment == BoundaryTreatment::mirror
                                    ? mirror::mirrored_faces(domain)
                                    : 0u;
  unsigned int traction_faces = 0;
  for (unsigned int part = 0; part < domain.n_boundary_parts() && part < 32; ++part)
    if ((domain.condition(part) == BoundaryCondition::free ||
         domain.condition(part) == BoundaryCondition::roller) &&
        !(mirrored & (1u << part)))
      traction_faces |= 1u << part;

  // Each component of each particle is held (zero), eliminated through its traction row, or
  // kept with its row of div sigma: index[i][c] numbers it among its own.
  enum class Role
  {
    held,
    eliminated,
    kept
  };
  std::vector<std::array<Role, dim>> role(n);
  std::vector<std::array<int, dim>> index(n);
  std::vector<std::pair<unsigned int, unsigned int>> kept, eliminated;
  DiscreteProblem<dim> problem;
  problem.n_components = dim;
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int c = 0; c < dim; ++c)
    {
      if (elastic::is_held(domain, set.faces[i], c))
      {
        role[i][c] = Role::held;
        index[i][c] = -1;
      }
      else if (set.faces[i] & traction_faces)
      {
        role[i][c] = Role::eliminated;
        index[i][c] = eliminated.size();
        eliminated.emplace_back(i, c);
      }
      else
      {
        role[i][c] = Role::kept;
        index[i][c] = kept.size();
        kept.emplace_back(i, c);
        problem.coordinates.push_back(set.position[i]);
        problem.components.push_back(c);
      }
    }
  const unsigned int n_kept = kept.size(), n_eliminated = eliminated.size();

  // The operators as assembled, on the set or on its extension by ghosts. For component c, their
  // column j is target[c][j].sign times the unknown target[c][j].index of its role: a ghost's
  // component c is its source's with the sign of c's mirror across the faces it lies beyond.
  const ParticleOperators<dim>& assembled_on =
      assembly.extension ? assembly.on_extension : assembly.operators;
  struct Target
  {
    Role role;
    unsigned int index;
    double sign;
  };
  const unsigned int n_columns = assembled_on.hessian[0].n();
  std::array<std::vector<Target>, dim> target;
  for (unsigned int c = 0; c < dim; ++c)
  {
    const std::array<double, 2 * dim> face_sign = elastic::component_signs(domain, c);
    target[c].resize(n_columns);
    for (unsigned int j = 0; j < n_columns; ++j)
    {
      const unsigned int p = assembly.extension ? assembly.extension->source_of(j) : j;
      target[c][j] = {role[p][c], static_cast<unsigned int>(std::max(index[p][c], 0)),
                      assembly.extension ? assembly.extension->sign_of(j, face_sign) : 1.0};
    }
  }

  // The second derivatives for the rows of div sigma; the gradient for the traction and strain
  // rows.
  Operators hessian, gradient;
  for (unsigned int s = 0; s < n_symmetric(dim); ++s)
    hessian.push_back(&assembled_on.hessian[s]);
  for (unsigned int l = 0; l < dim; ++l)
    gradient.push_back(&assembled_on.gradient[l]);

  // sum_c sum_m coefficient[c][m] (operators[m] u_c) at particle i, summed per unknown: kept
  // ones into `on_kept`, eliminated ones into `on_eliminated`, held ones dropped.
  RowAccumulator on_kept(n_kept), on_eliminated(n_eliminated);
  const auto row_of = [&](const unsigned int i, const Operators& operators,
                          const std::array<std::vector<double>, dim>& coefficient) {
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int m = 0; m < operators.size(); ++m)
        if (coefficient[c][m] != 0.0)
        {
          const dealii::SparsityPattern& pattern = operators[m]->get_sparsity_pattern();
          const double* const values = square_row_values(*operators[m], i);
          const unsigned int length = pattern.row_length(i);
          for (unsigned int t = 0; t < length; ++t)
          {
            const Target& to = target[c][pattern.column_number(i, t)];
            const double value = coefficient[c][m] * (to.sign * values[t]);
            if (to.role == Role::kept)
              on_kept.add(to.index, value);
            else if (to.role == Role::eliminated)
              on_eliminated.add(to.index, value);
          }
        }
  };
  // The traction rows t_a = n_j C_ajcl G_l u_c = 0 of the eliminated components, n the outward
  // normal of the particle's traction faces: T_EE u_E + T_EK u_K = 0, so u_E = P u_K with
  // P = -T_EE^-1 T_EK on the kept unknowns the rows reach.
  SortedRows t_ee, t_ek;
  t_ek.n_columns = n_kept;
  t_ee.n_columns = n_eliminated;
  for (unsigned int e = 0; e < n_eliminated; ++e)
  {
    const auto [i, a] = eliminated[e];
    dealii::Tensor<1, dim> normal;
    if (domain.shape == Shape::box)
    {
      for (unsigned int face = 0; face < 2 * dim; ++face)
        if (set.faces[i] & traction_faces & (1u << face))
          normal[face / 2] += face % 2 == 0 ? -1.0 : 1.0;
      normal /= normal.norm();
    }
    else
      normal = set.outward_normal(i);
    std::array<std::vector<double>, dim> coefficient;
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int l = 0; l < dim; ++l)
      {
        double sum = 0.0;
        for (unsigned int j = 0; j < dim; ++j)
          sum += normal[j] * C(a * dim + j, c * dim + l);
        coefficient[c].push_back(sum);
      }
    row_of(i, gradient, coefficient);
    on_kept.end_row(t_ek);
    on_eliminated.end_row(t_ee);
  }
  std::vector<unsigned int> reached;
  {
    std::vector<bool> is_reached(n_kept, false);
    for (const unsigned int k : t_ek.column)
      is_reached[k] = true;
    for (unsigned int k = 0; k < n_kept; ++k)
      if (is_reached[k])
        reached.push_back(k);
  }
  using Entries = std::vector<std::pair<unsigned int, double>>;
  std::vector<Entries> elimination(n_eliminated);
  if (n_eliminated > 0)
  {
    std::vector<int> reached_index(n_kept, -1);
    for (unsigned int t = 0; t < reached.size(); ++t)
      reached_index[reached[t]] = t;
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(n_eliminated, reached.size());
    for (unsigned int e = 0; e < n_eliminated; ++e)
      for (std::size_t t = t_ek.start[e]; t < t_ek.start[e + 1]; ++t)
        right(e, reached_index[t_ek.column[t]]) = -t_ek.value[t];
    // T_EE is sparse, a face's rows reaching its particles within one support, and so are its
    // factors; its inverse is not, and P couples each eliminated component to every kept one
    // its face reaches.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(t_ee.column.size());
    Eigen::VectorXd column_sum = Eigen::VectorXd::Zero(n_eliminated);
    for (unsigned int e = 0; e < n_eliminated; ++e)
      for (std::size_t t = t_ee.start[e]; t < t_ee.start[e + 1]; ++t)
      {
        entries.emplace_back(e, t_ee.column[t], t_ee.value[t]);
        column_sum[t_ee.column[t]] += std::abs(t_ee.value[t]);
      }
    Eigen::SparseMatrix<double> t_ee_matrix(n_eliminated, n_eliminated);
    t_ee_matrix.setFromTriplets(entries.begin(), entries.end());
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(t_ee_matrix);
    const double rcond =
        lu.info() == Eigen::Success
            ? Eigen::internal::rcond_estimate_helper(column_sum.maxCoeff(), SparseLUSolves(lu))
            : 0.0;
    if (!(rcond >= minimum_traction_condition))
    {
      std::ostringstream message;
      message << "entry 'Elastic form' = direct: the traction rows sigma . n = 0 do not "
                 "determine the "
              << n_eliminated
              << " displacement components on the free faces they eliminate (estimated "
                 "reciprocal condition number "
              << rcond << " < " << minimum_traction_condition << ") with the "
              << operator_description() << " gradient and 'Smoothing length ratio' "
              << settings.smoothing_length_ratio << "; another ratio or kind may";
      throw InputError(message.str());
    }
    // Column t of P is a solution of T_EE x = -T_EK e_t. Its entries below the unit roundoff
    // times its largest are dropped, which moves it by less than the solve's own error bound
    // (that times the condition number): along a face they decay geometrically away from the
    // particle of u_t, and most of P lies below.
    const Eigen::MatrixXd product = lu.solve(right);
    const double roundoff = std::numeric_limits<double>::epsilon() / 2;
    for (unsigned int t = 0; t < reached.size(); ++t)
    {
      const double negligible = roundoff * product.col(t).cwiseAbs().maxCoeff();
      for (unsigned int e = 0; e < n_eliminated; ++e)
        if (std::abs(product(e, t)) > negligible)
          elimination[e].emplace_back(reached[t], product(e, t));
    }
  }

  // The next row of `rows`: row_of() at particle i on the kept unknowns, the eliminated ones
  // through P.
  SortedRows eliminated_part;
  const auto add_row = [&](SortedRows& rows, const unsigned int i, const Operators& operators,
                           const std::array<std::vector<double>, dim>& coefficient) {
    row_of(i, operators, coefficient);
    if (n_eliminated > 0)
    {
      eliminated_part.start.assign(1, 0);
      eliminated_part.column.clear();
      eliminated_part.value.clear();
      on_eliminated.end_row(eliminated_part);
      for (std::size_t t = 0; t < eliminated_part.column.size(); ++t)
        for (const auto& [column, factor] : elimination[eliminated_part.column[t]])
          on_kept.add(column, eliminated_part.value[t] * factor);
    }
    on_kept.end_row(rows);
  };

  // -div sigma_a = -C_ajcl d_j d_l u_c at the kept components.
  SortedRows a_rows;
  a_rows.n_columns = n_kept;
  a_rows.start.reserve(n_kept + 1);
  for (unsigned int k = 0; k < n_kept; ++k)
  {
    const auto [i, a] = kept[k];
    std::array<std::vector<double>, dim> coefficient;
    for (unsigned int c = 0; c < dim; ++c)
    {
      coefficient[c].assign(n_symmetric(dim), 0.0);
      for (unsigned int j = 0; j < dim; ++j)
        for (unsigned int l = 0; l < dim; ++l)
          coefficient[c][symmetric_index<dim>(j, l)] -= C(a * dim + j, c * dim + l);
    }
    add_row(a_rows, i, hessian, coefficient);
  }
  problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  build_matrix(a_rows, *problem.patterns.back(), problem.A);
  problem.symmetric = false;

  // The strain du_x/dx at every particle, fixed ones included, from its gradient row.
  std::optional<SparseRowBuilder> strain_rows;
  if (with_strain)
  {
    const Operators x_derivative{gradient[0]};
    std::array<std::vector<double>, dim> coefficient;
    for (unsigned int c = 0; c < dim; ++c)
      coefficient[c] = {c == 0 ? 1.0 : 0.0};
    SortedRows strain;
    strain.n_columns = n_kept;
    for (unsigned int p = 0; p < n; ++p)
      add_row(strain, p, x_derivative, coefficient);
    strain_rows.emplace(n, n_kept);
    for (unsigned int p = 0; p < n; ++p)
    {
      strain_rows->reserve(p, strain.start[p + 1] - strain.start[p]);
      for (std::size_t t = strain.start[p]; t < strain.start[p + 1]; ++t)
        strain_rows->add(p, strain.column[t], strain.value[t]);
    }
  }
  elastic::finish(problem, strain_rows, set.position, domain.n_boundary_parts());
  return problem;
}

template DiscreteProblem<1> ParticleMethod<1>::direct_elastic_eigenproblem(const Domain<1>&,
                                                                           const ParticleSet<1>&,
                                                                           const Assembled&,
                                                                           bool) const;
template DiscreteProblem<2> ParticleMethod<2>::direct_elastic_eigenproblem(const Domain<2>&,
                                                                           const ParticleSet<2>&,
                                                                           const Assembled&,
                                                                           bool) const;
template DiscreteProblem<3> ParticleMethod<3>::direct_elastic_eigenproblem(const Domain<3>&,
                                                                           const ParticleSet<3>&,
                                                                           const Assembled&,
                                                                           bool) const;
} // namespace sphfem

#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_method.h>

#include <Eigen/Dense>

#include "elastic_components.h"
#include "mirror_signs.h"

#include <algorithm>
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
} // namespace

template <int dim>
DiscreteProblem<dim> ParticleMethod<dim>::direct_elastic_eigenproblem(const Domain<dim>& domain,
                                                                      const ParticleSet<dim>& set,
                                                                      const Assembled& assembly,
                                                                      const bool with_strain) const
{
  const unsigned int n = set.size();
  const Eigen::MatrixXd C = elastic::stiffness_matrix(*domain.equation);
  // Per displacement component c, the operators applied to u_c.
  using ComponentOperators = std::array<std::vector<const dealii::SparseMatrix<double>*>, dim>;

  // An operator as assembled, on the set or on its extension by ghosts, for component c: folded
  // with the signs of c's ghosts where there are ghosts.
  const ParticleOperators<dim>& assembled_on =
      assembly.extension ? assembly.on_extension : assembly.operators;
  std::optional<elastic::SharedFolds<dim>> folds;
  if (assembly.extension)
    folds.emplace(*assembly.extension);
  const auto for_component = [&](const dealii::SparseMatrix<double>& op,
                                 const unsigned int c) -> const dealii::SparseMatrix<double>* {
    return folds ? &folds->fold(op, elastic::component_signs(domain, c)) : &op;
  };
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

  // hessian[c][s] for the rows of div sigma; gradient[c][l] for the traction and strain rows,
  // where there are any.
  ComponentOperators gradient, hessian;
  for (unsigned int c = 0; c < dim; ++c)
  {
    for (unsigned int s = 0; s < n_symmetric(dim); ++s)
      hessian[c].push_back(for_component(assembled_on.hessian[s], c));
    if (n_eliminated > 0 || with_strain)
      for (unsigned int l = 0; l < dim; ++l)
        gradient[c].push_back(for_component(assembled_on.gradient[l], c));
  }

  // sum_c sum_m coefficient[c][m] (operators[c][m] u_c) at particle i, as (unknown, value)
  // pairs: kept ones into `on_kept`, eliminated ones into `on_eliminated`, held ones dropped.
  using Entries = std::vector<std::pair<unsigned int, double>>;
  const auto row_of = [&](const unsigned int i, const ComponentOperators& operators,
                          const std::array<std::vector<double>, dim>& coefficient, Entries& on_kept,
                          Entries& on_eliminated) {
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int m = 0; m < operators[c].size(); ++m)
        if (coefficient[c][m] != 0.0)
          for (auto entry = operators[c][m]->begin(i); entry != operators[c][m]->end(i); ++entry)
          {
            const unsigned int p = entry->column();
            const double value = coefficient[c][m] * entry->value();
            if (role[p][c] == Role::kept)
              on_kept.emplace_back(index[p][c], value);
            else if (role[p][c] == Role::eliminated)
              on_eliminated.emplace_back(index[p][c], value);
          }
  };
  // The traction rows t_a = n_j C_ajcl G_l u_c = 0 of the eliminated components, n the outward
  // normal of the particle's traction faces: T_EE u_E + T_EK u_K = 0, so u_E = P u_K with
  // P = -T_EE^-1 T_EK on the kept unknowns the rows reach.
  Eigen::MatrixXd t_ee = Eigen::MatrixXd::Zero(n_eliminated, n_eliminated);
  std::vector<Entries> t_ek(n_eliminated);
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
    Entries on_eliminated;
    row_of(i, gradient, coefficient, t_ek[e], on_eliminated);
    for (const auto& [f, value] : on_eliminated)
      t_ee(e, f) += value;
  }
  std::vector<unsigned int> reached;
  {
    std::vector<bool> is_reached(n_kept, false);
    for (const Entries& row : t_ek)
      for (const auto& entry : row)
        is_reached[entry.first] = true;
    for (unsigned int k = 0; k < n_kept; ++k)
      if (is_reached[k])
        reached.push_back(k);
  }
  std::vector<Entries> elimination(n_eliminated);
  if (n_eliminated > 0)
  {
    std::vector<int> reached_index(n_kept, -1);
    for (unsigned int t = 0; t < reached.size(); ++t)
      reached_index[reached[t]] = t;
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(n_eliminated, reached.size());
    for (unsigned int e = 0; e < n_eliminated; ++e)
      for (const auto& [k, value] : t_ek[e])
        right(e, reached_index[k]) -= value;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(t_ee);
    const double rcond = lu.rcond();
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
    const Eigen::MatrixXd product = lu.solve(right);
    for (unsigned int e = 0; e < n_eliminated; ++e)
      for (unsigned int t = 0; t < reached.size(); ++t)
        if (product(e, t) != 0.0)
          elimination[e].emplace_back(reached[t], product(e, t));
  }

  // Row `row` of `builder`: row_of() at particle i on the kept unknowns, the eliminated ones
  // through P.
  Entries on_kept, on_eliminated;
  const auto add_row = [&](SparseRowBuilder& builder, const unsigned int row, const unsigned int i,
                           const ComponentOperators& operators,
                           const std::array<std::vector<double>, dim>& coefficient) {
    on_kept.clear();
    on_eliminated.clear();
    row_of(i, operators, coefficient, on_kept, on_eliminated);
    // The row's room at once, instead of growing it entry by entry.
    std::size_t n_entries = on_kept.size();
    for (const auto& [e, value] : on_eliminated)
      n_entries += elimination[e].size();
    builder.reserve(row, n_entries);
    for (const auto& [column, value] : on_kept)
      builder.add(row, column, value);
    for (const auto& [e, value] : on_eliminated)
      for (const auto& [column, factor] : elimination[e])
        builder.add(row, column, value * factor);
  };

  // -div sigma_a = -C_ajcl d_j d_l u_c at the kept components.
  SparseRowBuilder a_rows(n_kept, n_kept);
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
    add_row(a_rows, k, i, hessian, coefficient);
  }
  problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  a_rows.build(*problem.patterns.back(), problem.A);
  problem.symmetric = false;

  // The strain du_x/dx at every particle, fixed ones included, from its gradient row.
  std::optional<SparseRowBuilder> strain_rows;
  if (with_strain)
  {
    ComponentOperators x_derivative;
    std::array<std::vector<double>, dim> coefficient;
    x_derivative[0] = {gradient[0][0]};
    coefficient[0] = {1.0};
    strain_rows.emplace(n, n_kept);
    for (unsigned int p = 0; p < n; ++p)
      add_row(*strain_rows, p, p, x_derivative, coefficient);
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

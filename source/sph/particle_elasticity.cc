#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/neighbour_list.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/mpi.h>

#include <Eigen/Dense>

#include "elastic_components.h"
#include "mirror_signs.h"
#include "nested_stiffness.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>
#include <vector>

namespace sphfem
{
using elastic::component_signs;
using elastic::gradient_component_signs;
using elastic::is_held;
using elastic::stiffness_matrix;

namespace
{
/// The stress increment of a nested form about the pre-stress s = sigma_0 / mu, as the matrix
/// of G_cl -> tau_aj (formulas section 14): total Lagrangian, the nominal stress of St
/// Venant-Kirchhoff, C eps + G s; updated Lagrangian, sigma / rho^2 with the density of the
/// continuity equation (2 tr(G) s) and the Truesdell rate, C eps + G s + s G^T + tr(G) s, or the
/// Jaumann rate, C eps + W s - s W + 2 tr(G) s with W = (G - G^T) / 2.
template <int dim>
Eigen::MatrixXd prestressed_stiffness_matrix(const Eigen::MatrixXd& C,
                                             const Eigen::MatrixXd& s,
                                             const LagrangianForm form,
                                             const StressRate rate)
{
  Eigen::MatrixXd D = C;
  const auto delta = [](const unsigned int p, const unsigned int q) { return p == q ? 1.0 : 0.0; };
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int l = 0; l < dim; ++l)
        {
          double& entry = D(a * dim + j, c * dim + l);
          if (form == LagrangianForm::total || rate == StressRate::truesdell)
          {
            entry += delta(a, c) * s(l, j);
            if (form == LagrangianForm::updated)
              entry += delta(j, c) * s(a, l) + delta(c, l) * s(a, j);
          }
          else
            entry += 0.5 * (delta(a, c) * s(l, j) - delta(a, l) * s(c, j) - s(a, c) * delta(l, j) +
                            s(a, l) * delta(c, j)) +
                     2.0 * delta(c, l) * s(a, j);
        }
  return D;
}

/// lambda / mu of an isotropic C / mu = (lambda / mu) delta_aj delta_cl + delta_ac delta_jl +
/// delta_al delta_jc; InputError for another material, which the non-nested form cannot split
/// into a shear Laplacian and grad div.
template <int dim>
double isotropic_lame_ratio(const Eigen::MatrixXd& C)
{
  const double ratio = C(0, 0) - 2.0;
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int l = 0; l < dim; ++l)
        {
          const double isotropic = (a == j && c == l ? ratio : 0.0) +
                                   (a == c && j == l ? 1.0 : 0.0) + (a == l && j == c ? 1.0 : 0.0);
          if (std::abs(C(a * dim + j, c * dim + l) - isotropic) > 1e-12 * std::abs(C(0, 0)))
            throw InputError("entry 'Elastic form' = non-nested: mu lap u + (lambda + mu) grad "
                             "div u holds for an isotropic material only");
        }
  return ratio;
}
/// The rows of the unknowns shared out among the MPI ranks in contiguous blocks.
template <int dim>
void share_rows_among_ranks(DiscreteProblem<dim>& problem, const bool with_strain)
{
  if (parallel::n_ranks() == 1)
    return;
  if (with_strain)
    throw InputError("with 'Equation = elasticity' the particle kinds run transients on one MPI "
                     "rank only");
  const unsigned int n_unknowns = problem.coordinates.size();
  const std::size_t ranks = parallel::n_ranks(),
                    rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  auto distributed = std::make_shared<DistributedMatrixPair>();
  distributed->owned = dealii::IndexSet(n_unknowns);
  distributed->owned.add_range(n_unknowns * rank / ranks, n_unknowns * (rank + 1) / ranks);
  distribute(problem.A, distributed->owned, distributed->A);
  distributed->identity_mass = problem.B.empty();
  if (!problem.B.empty())
    distribute(problem.B, distributed->owned, distributed->B);
  problem.distributed = distributed;
  problem.A.clear();
  problem.B.clear();
}
} // namespace

template <int dim>
DiscreteProblem<dim> ParticleMethod<dim>::elastic_eigenproblem(const Domain<dim>& domain,
                                                               const unsigned int intervals,
                                                               const bool with_strain) const
{
  const ParticleSet<dim> set = particles(domain, intervals);
  const unsigned int n = set.size();

  // G_l for each component c, folded with that component's ghost signs: gradient[c][l].
  // The nested forms take the gradient alone.
  const bool gradient_only = settings.elastic_form == ElasticForm::nested ||
                             settings.elastic_form == ElasticForm::nested_difference;
  const bool fold_onto_particles = false;
  const Assembled assembly =
      assembled(set, domain, component_signs(domain, 0), gradient_only, fold_onto_particles);
  if (settings.elastic_form == ElasticForm::direct)
    return direct_elastic_eigenproblem(domain, set, assembly, with_strain);
  std::optional<elastic::SharedFolds<dim>> folds;
  if (assembly.extension)
    folds.emplace(*assembly.extension);
  std::array<std::array<const dealii::SparseMatrix<double>*, dim>, dim> gradient;
  for (unsigned int c = 0; c < dim; ++c)
    for (unsigned int l = 0; l < dim; ++l)
      gradient[c][l] =
          folds ? &folds->fold(assembly.on_extension.gradient[l], component_signs(domain, c))
                : &assembly.operators.gradient[l];

  // The free unknowns, particle by particle, component by component.
  std::vector<std::array<int, dim>> unknown(n);
  DiscreteProblem<dim> problem;
  problem.n_components = dim;
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int c = 0; c < dim; ++c)
    {
      unknown[i][c] = -1;
      if (!is_held(domain, set.faces[i], c))
      {
        unknown[i][c] = problem.coordinates.size();
        problem.coordinates.push_back(set.position[i]);
        problem.components.push_back(c);
      }
    }
  const unsigned int n_unknowns = problem.coordinates.size();
  Eigen::MatrixXd prestress(dim, dim);
  for (unsigned int a = 0; a < dim; ++a)
    for (unsigned int b = 0; b < dim; ++b)
      prestress(a, b) = domain.equation->prestress(a, b);
  const bool updated_prestress =
      domain.equation->prestressed() && settings.lagrangian_form == LagrangianForm::updated;
  // Monaghan's artificial stress (JCP 159, 2000) at the pre-stress, rho^2 R = -epsilon times
  // the tensile principal part of sigma_0, frozen there as in his stability analysis.
  Eigen::MatrixXd artificial_stress = Eigen::MatrixXd::Zero(dim, dim);
  if (updated_prestress && settings.artificial_stress > 0.0)
  {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> principal(prestress);
    for (unsigned int a = 0; a < dim; ++a)
      if (principal.eigenvalues()[a] > 0.0)
        artificial_stress -= settings.artificial_stress * principal.eigenvalues()[a] *
                             principal.eigenvectors().col(a) *
                             principal.eigenvectors().col(a).transpose();
  }
  const bool with_artificial_stress = !artificial_stress.isZero(0.0);
  const Eigen::MatrixXd C =
      domain.equation->prestressed()
          ? prestressed_stiffness_matrix<dim>(stiffness_matrix(*domain.equation), prestress,
                                              settings.lagrangian_form, settings.stress_rate)
          : stiffness_matrix(*domain.equation);

  // With mirror ghosts the body is one cell of its reflections, and a particle on m mirror
  // faces is shared by 2^m of them: that fraction of its strain energy and of its mass is the
  // cell's, so that the varied energy is the sum form on the reflected set.
  std::vector<double> share(n, 1.0);
  if (assembly.extension)
  {
    const unsigned int mirrored = settings.boundary_treatment == BoundaryTreatment::mirror
                                      ? mirror::mirrored_faces(domain)
                                      : 0u;
    const std::array<bool, dim> periodic = mirror::periodic_axes(domain);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int face = 0; face < 2 * dim; ++face)
        if ((set.faces[i] & mirrored & (1u << face)) && !periodic[face / 2])
          share[i] *= 0.5;
  }

  // The strain rows eps_cl = G_l u_c of particle p on the unknowns it reaches: strain.row(c dim
  // + l), with columns[t] the unknown of column t.
  std::vector<int> local_of(n_unknowns, -1);
  std::vector<unsigned int> columns;
  Eigen::MatrixXd strain;
  const auto gather_strain = [&](const unsigned int p) {
    for (const unsigned int column : columns)
      local_of[column] = -1;
    columns.clear();
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int l = 0; l < dim; ++l)
        for (auto entry = gradient[c][l]->begin(p); entry != gradient[c][l]->end(p); ++entry)
        {
          const int u = unknown[entry->column()][c];
          if (u >= 0 && local_of[u] < 0)
          {
            local_of[u] = columns.size();
            columns.push_back(u);
          }
        }
    strain.setZero(dim * dim, columns.size());
    for (unsigned int c = 0; c < dim; ++c)
      for (unsigned int l = 0; l < dim; ++l)
        for (auto entry = gradient[c][l]->begin(p); entry != gradient[c][l]->end(p); ++entry)
        {
          const int u = unknown[entry->column()][c];
          if (u >= 0)
            strain(c * dim + l, local_of[u]) += entry->value();
        }
  };

  // Every particle's strain rows, where more than one pass needs them.
  const bool hourglass_control = settings.hourglass_control > 0.0;
  std::vector<Eigen::MatrixXd> strains;
  std::vector<std::vector<unsigned int>> strain_unknowns;
  if (settings.elastic_form != ElasticForm::nested || hourglass_control)
  {
    strains.resize(n);
    strain_unknowns.resize(n);
    for (unsigned int p = 0; p < n; ++p)
    {
      gather_strain(p);
      strains[p] = strain;
      strain_unknowns[p] = columns;
    }
  }

  // With hourglass control or the updated-Lagrangian pre-stress the sum form's rows become
  // accelerations, K / (share V), beside the pair terms', and the mass the identity: neither
  // is the variation of an energy.
  const bool acceleration_rows = hourglass_control || updated_prestress;
  SparseRowBuilder a_rows(n_unknowns, n_unknowns);
  std::vector<double> row_scale(n_unknowns, 1.0);
  if (settings.elastic_form == ElasticForm::nested && acceleration_rows)
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int c = 0; c < dim; ++c)
        if (unknown[i][c] >= 0)
          row_scale[unknown[i][c]] = 1.0 / (share[i] * set.volume[i]);
  if (settings.elastic_form == ElasticForm::nested)
  {
    // K = sum_p V_p eps_p^T C eps_p over every particle, held ones included: their strain
    // stores energy too.
    std::vector<double> weight(n);
    for (unsigned int p = 0; p < n; ++p)
      weight[p] = share[p] * set.volume[p];
    const elastic::StrainColumns<dim> strain_of =
        elastic::strain_columns<dim>(gradient, unknown, n_unknowns);
    const SortedRows stiffness =
        elastic::nested_stiffness(strain_of, problem.components, weight, C);
    if (acceleration_rows)
      for (unsigned int u = 0; u < n_unknowns; ++u)
        for (std::size_t k = stiffness.start[u]; k < stiffness.start[u + 1]; ++k)
          a_rows.add(u, stiffness.column[k], row_scale[u] * stiffness.value[k]);
    else
    {
      problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
      build_matrix(stiffness, *problem.patterns.back(), problem.A);
      SparseRowBuilder mass(n_unknowns, n_unknowns);
      for (unsigned int i = 0; i < n; ++i)
        for (unsigned int c = 0; c < dim; ++c)
          if (unknown[i][c] >= 0)
            mass.add(unknown[i][c], unknown[i][c], share[i] * set.volume[i]);
      problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
      mass.build(*problem.patterns.back(), problem.B);
      problem.symmetric = true;
    }
  }
  else
  {
    // The non-nested form: mu lap_h u + (lambda + mu) grad div u, the Laplacian the kind's own,
    // each component's folded with its ghosts' signs; grad div nested as sigma below with
    // C' = (lambda / mu + 1) delta_aj delta_cl.
    Eigen::MatrixXd divergence_stiffness = C;
    if (settings.elastic_form == ElasticForm::non_nested)
    {
      divergence_stiffness.setZero();
      const double ratio = isotropic_lame_ratio<dim>(C);
      for (unsigned int a = 0; a < dim; ++a)
        for (unsigned int c = 0; c < dim; ++c)
          divergence_stiffness(a * dim + a, c * dim + c) = ratio + 1.0;
      for (unsigned int a = 0; a < dim; ++a)
      {
        const dealii::SparseMatrix<double>* laplacian =
            folds ? &folds->fold(assembly.on_extension.laplacian, component_signs(domain, a))
                  : &assembly.operators.laplacian;
        for (unsigned int i = 0; i < n; ++i)
          if (unknown[i][a] >= 0)
            for (auto entry = laplacian->begin(i); entry != laplacian->end(i); ++entry)
              if (const int u = unknown[entry->column()][a]; u >= 0)
                a_rows.add(unknown[i][a], u, -entry->value());
      }
    }

    // -div sigma_a = -sum_j G_j sigma_aj at the free particles, sigma = C eps. A ghost's strain
    // eps_cl is its source's times the sign of u_c's ghosts and -1 across a face normal to
    // axis l; its stress is C of that, which is no signed copy of its source's stress where
    // the signs of the strain components differ (a fixed face: no reflection of an isotropic
    // solid is odd in every component). So the divergence is taken strain component by
    // strain component, G_j folded with the signs of eps_cl: divergence[j][c dim + l].
    std::array<std::vector<const dealii::SparseMatrix<double>*>, dim> divergence;
    for (unsigned int j = 0; j < dim; ++j)
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int l = 0; l < dim; ++l)
          divergence[j].push_back(folds ? &folds->fold(assembly.on_extension.gradient[j],
                                                       gradient_component_signs(domain, c, l))
                                        : &assembly.operators.gradient[j]);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int a = 0; a < dim; ++a)
        if (unknown[i][a] >= 0)
          for (unsigned int j = 0; j < dim; ++j)
            for (unsigned int cl = 0; cl < dim * dim; ++cl)
              if (const double stiffness = divergence_stiffness(a * dim + j, cl); stiffness != 0.0)
                for (auto entry = divergence[j][cl]->begin(i); entry != divergence[j][cl]->end(i);
                     ++entry)
                {
                  const unsigned int p = entry->column();
                  const double factor = -entry->value() * stiffness;
                  for (unsigned int t = 0; t < strain_unknowns[p].size(); ++t)
                    a_rows.add(unknown[i][a], strain_unknowns[p][t], factor * strains[p](cl, t));
                }
    problem.symmetric = false;
  }

  if (hourglass_control || updated_prestress)
  {
    const ParticleSet<dim>& extended = assembly.extension ? assembly.extension->particles() : set;
    const auto kernel = create_kernel(settings.kernel, dim);
    const NeighbourList<dim> neighbours(extended, kernel->support_factor());
    // The signs a ghost's u_d and H_dl carry, as face signs.
    std::array<std::array<double, 2 * dim>, dim> displacement_sign;
    std::array<std::array<double, 2 * dim>, dim * dim> gradient_sign;
    for (unsigned int d = 0; d < dim; ++d)
    {
      displacement_sign[d] = component_signs(domain, d);
      for (unsigned int l = 0; l < dim; ++l)
        gradient_sign[d * dim + l] = gradient_component_signs(domain, d, l);
    }
    const auto sign = [&](const unsigned int b, const std::array<double, 2 * dim>& face_sign) {
      return assembly.extension ? assembly.extension->sign_of(b, face_sign) : 1.0;
    };
    // Ganzenmueller's penalty (CMAME 286, 2015), linearised about the reference: the pair
    // (a, b) at X_ab = X_a - X_b with unit vector n errs by e_ab = u_a - u_b -
    // (H_a + H_b) X_ab / 2, H the displacement gradient from G, and the force on a is
    // -alpha E sum_b V_a V_b W_ab / |X_ab|^2 n n^T e_ab; divided by mu and by the mass V_a.
    double hourglass_coefficient = 0.0;
    if (hourglass_control)
    {
      const auto constants = domain.equation->expression_constants();
      if (!constants.count("E") || !constants.count("mu"))
        throw InputError("entry 'Hourglass control': the penalty is scaled by Young's modulus, "
                         "which 'Equation = " +
                         domain.equation->name() + "' does not have");
      hourglass_coefficient = settings.hourglass_control * constants.at("E") / constants.at("mu");
    }
    for (unsigned int a = 0; a < n; ++a)
    {
      // W(dx) of the artificial stress's f_ab, dx the spacing a's smoothing length is made of.
      const double h = set.smoothing_length[a];
      const double artificial_stress_reference =
          with_artificial_stress ? kernel->value(h / settings.smoothing_length_ratio, h) : 1.0;
      for (const unsigned int b : neighbours.of(a))
      {
        if (b == a)
          continue;
        const unsigned int source = assembly.extension ? assembly.extension->source_of(b) : b;
        const dealii::Tensor<1, dim> X = extended.position[a] - extended.position[b];
        const double distance = X.norm();
        const dealii::Tensor<1, dim> normal = X / distance;
        const Kernel::Radial radial = kernel->radial(distance, set.smoothing_length[a]);
        // The updated-Lagrangian kernel moves: grad_a W_ab varies by H(X_ab) (u_a - u_b),
        // H = W'' n n^T + W' / r (I - n n^T), and carries the pre-stress of both particles,
        // 2 sigma_0 / rho^2; the acceleration of a gains 2 sum_b V_b sigma_0 H (u_a - u_b).
        Eigen::MatrixXd pair_stiffness = Eigen::MatrixXd::Zero(dim, dim);
        if (updated_prestress)
        {
          Eigen::MatrixXd hessian(dim, dim);
          for (unsigned int c = 0; c < dim; ++c)
            for (unsigned int d = 0; d < dim; ++d)
              hessian(c, d) = (radial.second - radial.first / distance) * normal[c] * normal[d] +
                              (c == d ? radial.first / distance : 0.0);
          pair_stiffness = -2.0 * extended.volume[b] * prestress * hessian;
          // The artificial stress's pair term, (R_a + R_b) f_ab^n grad_a W_ab with f_ab =
          // W_ab / W(dx), dx the spacing the smoothing length is made of, varies with the kernel
          // by f^n H + n f^(n-1) grad W grad W^T / W(dx).
          if (with_artificial_stress)
          {
            const double f = radial.value / artificial_stress_reference;
            const double n_exponent = settings.artificial_stress_exponent;
            Eigen::MatrixXd variation = std::pow(f, n_exponent) * hessian;
            for (unsigned int c = 0; c < dim; ++c)
              for (unsigned int d = 0; d < dim; ++d)
                variation(c, d) += n_exponent * std::pow(f, n_exponent - 1.0) /
                                   artificial_stress_reference * radial.first * normal[c] *
                                   radial.first * normal[d];
            pair_stiffness -= 2.0 * extended.volume[b] * artificial_stress * variation;
          }
        }
        const double pair =
            hourglass_coefficient * extended.volume[b] * radial.value / (distance * distance);
        for (unsigned int c = 0; c < dim; ++c)
        {
          if (unknown[a][c] < 0)
            continue;
          const unsigned int row = unknown[a][c];
          for (unsigned int d = 0; d < dim; ++d)
          {
            const double hourglass_stiffness = pair * normal[c] * normal[d];
            const double stiffness = hourglass_stiffness + pair_stiffness(c, d);
            if (unknown[a][d] >= 0)
              a_rows.add(row, unknown[a][d], stiffness);
            if (unknown[source][d] >= 0)
              a_rows.add(row, unknown[source][d], -stiffness * sign(b, displacement_sign[d]));
            if (!hourglass_control)
              continue;
            for (unsigned int l = 0; l < dim; ++l)
            {
              const double weight = -0.5 * hourglass_stiffness * X[l];
              const unsigned int dl = d * dim + l;
              for (unsigned int t = 0; t < strain_unknowns[a].size(); ++t)
                a_rows.add(row, strain_unknowns[a][t], weight * strains[a](dl, t));
              const double image_weight = weight * sign(b, gradient_sign[dl]);
              for (unsigned int t = 0; t < strain_unknowns[source].size(); ++t)
                a_rows.add(row, strain_unknowns[source][t], image_weight * strains[source](dl, t));
            }
          }
        }
      }
    }
    problem.symmetric = false;
  }
  // The rows gathered in a_rows, unless K alone is A.
  if (problem.A.empty())
  {
    problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    a_rows.build(*problem.patterns.back(), problem.A);
  }

  // The strain du_x/dx at every particle, fixed ones included, from its strain row (0, 0).
  std::optional<SparseRowBuilder> strain_rows;
  if (with_strain)
  {
    strain_rows.emplace(n, n_unknowns);
    for (unsigned int p = 0; p < n; ++p)
    {
      gather_strain(p);
      for (unsigned int t = 0; t < columns.size(); ++t)
        strain_rows->add(p, columns[t], strain(0, t));
    }
  }
  elastic::finish(problem, strain_rows, set.position, domain.n_boundary_parts());
  return problem;
}

template <int dim>
void elastic::finish(DiscreteProblem<dim>& problem,
                     std::optional<SparseRowBuilder>& strain_rows,
                     const std::vector<dealii::Point<dim>>& positions,
                     const unsigned int n_boundary_parts)
{
  if (strain_rows)
  {
    problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    strain_rows->build(*problem.patterns.back(), problem.strain);
    problem.strain_points = positions;
    problem.strain_of_boundary_load.resize(n_boundary_parts);
  }
  problem.field_output = make_point_cloud_output<dim>(problem.coordinates, problem.components, dim);
  share_rows_among_ranks(problem, strain_rows.has_value());
}

template DiscreteProblem<1>
ParticleMethod<1>::elastic_eigenproblem(const Domain<1>&, unsigned int, bool) const;
template DiscreteProblem<2>
ParticleMethod<2>::elastic_eigenproblem(const Domain<2>&, unsigned int, bool) const;
template DiscreteProblem<3>
ParticleMethod<3>::elastic_eigenproblem(const Domain<3>&, unsigned int, bool) const;
template void elastic::finish(DiscreteProblem<1>&,
                              std::optional<SparseRowBuilder>&,
                              const std::vector<dealii::Point<1>>&,
                              unsigned int);
template void elastic::finish(DiscreteProblem<2>&,
                              std::optional<SparseRowBuilder>&,
                              const std::vector<dealii::Point<2>>&,
                              unsigned int);
template void elastic::finish(DiscreteProblem<3>&,
                              std::optional<SparseRowBuilder>&,
                              const std::vector<dealii::Point<3>>&,
                              unsigned int);
} // namespace sphfem

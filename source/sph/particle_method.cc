#include <sphfem/core/domain.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace sphfem
{
namespace
{
const SelectionTable<ParticleDistribution>& distribution_names()
{
  static const SelectionTable<ParticleDistribution> names{
      {"uniform", ParticleDistribution::uniform},
      {"perturbed", ParticleDistribution::perturbed},
      {"graded", ParticleDistribution::graded}};
  return names;
}
} // namespace

ParticleSet ParticleSettings::make_particles(const double length, const unsigned int n) const
{
  ParticleSet particles = distribution == ParticleDistribution::perturbed
                              ? ParticleSet::perturbed(n, length, perturbation, random_seed)
                          : distribution == ParticleDistribution::graded
                              ? ParticleSet::graded(n, length, grading_ratio)
                              : ParticleSet::uniform(n, length, half_end_volumes);
  particles.set_smoothing_lengths(smoothing_length_ratio);
  return particles;
}

void ParticleMethod::declare_particle_parameters(dealii::ParameterHandler& prm)
{
  declare_entry(prm, "Number of particles", "101", dealii::Patterns::Integer(3),
                "Particles on the bar, both end particles included.");
  declare_entry(prm, "Particle distribution", "uniform", distribution_names().pattern(),
                "uniform: x_j = j L / (N - 1); perturbed: interior particles moved randomly by "
                "up to 'Perturbation' of the spacing; graded: spacing growing geometrically from "
                "left to right, the last spacing 'Grading ratio' times the first. Volumes from the "
                "midpoints between neighbours, except for "
                "uniform particles, which all get L / (N - 1) unless 'Half end volumes' is set.");
  declare_entry(prm, "Half end volumes", "false", dealii::Patterns::Bool(),
                "uniform particles: give the two end particles half a volume.");
  declare_entry(prm, "Perturbation", "0.3", dealii::Patterns::Double(0.0, 0.45),
                "perturbed particles: the largest move, as a fraction of the spacing.");
  declare_entry(prm, "Grading ratio", "4", PositiveDouble(),
                "graded particles: the last spacing over the first, kept at every number of "
                "particles so that refinement keeps the shape of the distribution.");
  declare_entry(prm, "Random seed", "1", dealii::Patterns::Integer(0),
                "perturbed particles: seed of the random moves, so that a set is reproducible.");
  declare_entry(prm, "Kernel", "cubic-spline", dealii::Patterns::Selection(kernel_names()),
                "Smoothing kernel W (formulas section 2).");
  declare_entry(prm, "Smoothing length ratio", "2", PositiveDouble(),
                "h / dx: each particle's smoothing length is this times its local spacing.");
}

void ParticleMethod::parse_parameters(dealii::ParameterHandler& prm)
{
  settings.n_particles = prm.get_integer("Number of particles");
  settings.distribution = distribution_names().value(prm.get("Particle distribution"));
  settings.half_end_volumes = prm.get_bool("Half end volumes");
  settings.perturbation = prm.get_double("Perturbation");
  settings.grading_ratio = prm.get_double("Grading ratio");
  settings.random_seed = prm.get_integer("Random seed");
  settings.kernel = prm.get("Kernel");
  settings.smoothing_length_ratio = prm.get_double("Smoothing length ratio");
  parse_operator_parameters(prm);
}

std::string ParticleMethod::description(const Domain<1>&) const
{
  std::ostringstream text;
  text << operator_description() << ", " << settings.kernel
       << ", h = " << settings.smoothing_length_ratio << " dx, " << settings.n_particles << " "
       << distribution_names().name(settings.distribution) << " particles";
  return text.str();
}

ParticleOperators ParticleMethod::operators(const ParticleSet& particles, const double length) const
{
  const auto kernel = create_kernel(settings.kernel);
  try
  {
    return assemble(particles, *kernel);
  }
  catch (const SingularMomentMatrix& singular)
  {
    // Find the smallest ratio, in steps of 0.05, with which every particle can be solved.
    ParticleSettings larger = settings;
    std::ostringstream advice;
    for (unsigned int step = 1; step <= 200; ++step)
    {
      larger.smoothing_length_ratio = std::round(20 * settings.smoothing_length_ratio + step) / 20;
      try
      {
        assemble(larger.make_particles(length, particles.size()), *kernel);
        advice << "; a 'Smoothing length ratio' of " << larger.smoothing_length_ratio
               << " would do";
        break;
      }
      catch (const SingularMomentMatrix&)
      {
      }
    }
    if (advice.str().empty())
      advice << "; no 'Smoothing length ratio' up to " << larger.smoothing_length_ratio
             << " would do: use more particles";
    std::ostringstream message;
    message << singular.what() << " with 'Smoothing length ratio' "
            << settings.smoothing_length_ratio << " and " << particles.size() << " particles"
            << advice.str();
    throw InputError(message.str());
  }
}

namespace
{
/// Indices 0..n-1 split into the unknowns that stay, and the free-end particles that are
/// eliminated through their D1 rows; fixed-end particles belong to neither.
struct EndElimination
{
  std::vector<unsigned int> kept;
  std::vector<unsigned int> eliminated;

  EndElimination(const unsigned int n, const Domain<1>& domain)
  {
    for (unsigned int i = 0; i < n; ++i)
    {
      const bool is_end = i == 0 || i + 1 == n;
      const BoundaryCondition condition = domain.condition(i == 0 ? 0 : 1);
      if (!is_end)
        kept.push_back(i);
      else if (condition == BoundaryCondition::free)
        eliminated.push_back(i);
    }
  }
};

dealii::Point<1> at(const double x)
{
  return dealii::Point<1>(x);
}
} // namespace

DiscreteProblem<1> ParticleMethod::eigenproblem(const Domain<1>& domain,
                                                const unsigned int intervals) const
{
  const double length = domain.edge_lengths[0];
  const ParticleSet particles = settings.make_particles(length, intervals + 1);
  const ParticleOperators ops = operators(particles, length);
  const EndElimination ends(particles.size(), domain);
  const unsigned int n_kept = ends.kept.size(), n_eliminated = ends.eliminated.size();

  std::vector<int> kept_index(particles.size(), -1), eliminated_index(particles.size(), -1);
  for (unsigned int k = 0; k < n_kept; ++k)
    kept_index[ends.kept[k]] = k;
  for (unsigned int b = 0; b < n_eliminated; ++b)
    eliminated_index[ends.eliminated[b]] = b;

  // u_B = -D1_BB^{-1} D1_BK u_K from the free ends' D1 rows (u'_b = 0).
  dealii::FullMatrix<double> d1_bb(n_eliminated, n_eliminated), elimination(n_eliminated, n_kept);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (auto entry = ops.first.begin(ends.eliminated[b]);
         entry != ops.first.end(ends.eliminated[b]); ++entry)
    {
      if (eliminated_index[entry->column()] >= 0)
        d1_bb(b, eliminated_index[entry->column()]) += entry->value();
      else if (kept_index[entry->column()] >= 0)
        elimination(b, kept_index[entry->column()]) -= entry->value();
    }
  if (n_eliminated > 0)
  {
    d1_bb.gauss_jordan();
    dealii::FullMatrix<double> product(n_eliminated, n_kept);
    d1_bb.mmult(product, elimination);
    elimination = product;
  }

  std::vector<std::vector<std::pair<unsigned int, double>>> elimination_rows(n_eliminated);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (unsigned int l = 0; l < n_kept; ++l)
      if (elimination(b, l) != 0.0)
        elimination_rows[b].emplace_back(l, elimination(b, l));

  // A = -(D2_KK + D2_KB elimination).
  SparseRowBuilder a(n_kept, n_kept);
  for (unsigned int k = 0; k < n_kept; ++k)
    for (auto entry = ops.second.begin(ends.kept[k]); entry != ops.second.end(ends.kept[k]);
         ++entry)
    {
      const unsigned int column = entry->column();
      if (kept_index[column] >= 0)
        a.add(k, kept_index[column], -entry->value());
      else if (eliminated_index[column] >= 0)
        for (const auto& [l, value] : elimination_rows[eliminated_index[column]])
          a.add(k, l, -entry->value() * value);
    }

  DiscreteProblem<1> problem;
  problem.patterns = {std::make_shared<dealii::SparsityPattern>()};
  a.build(*problem.patterns[0], problem.A);
  for (const unsigned int i : ends.kept)
    problem.coordinates.push_back(at(particles.position[i]));
  problem.symmetric = false;
  return problem;
}

StaticSystem<1> ParticleMethod::static_system(const Domain<1>& domain,
                                              const StaticProblem<1>& problem,
                                              const unsigned int intervals) const
{
  const double length = domain.edge_lengths[0];
  const ParticleSet particles = settings.make_particles(length, intervals + 1);
  const ParticleOperators ops = operators(particles, length);
  const auto load = problem.make_load(domain);
  const unsigned int n = particles.size();

  SparseRowBuilder system(n, n);
  StaticSystem<1> result;
  result.rhs.reinit(n);
  const auto copy_row = [&](const dealii::SparseMatrix<double>& matrix, const unsigned int i,
                            const double factor) {
    for (auto entry = matrix.begin(i); entry != matrix.end(i); ++entry)
      system.add(i, entry->column(), factor * entry->value());
  };
  for (unsigned int i = 0; i < n; ++i)
  {
    const bool is_end = i == 0 || i + 1 == n;
    if (!is_end)
    {
      copy_row(ops.second, i, domain.tension);
      result.rhs[i] = -load->value(at(particles.position[i]));
      continue;
    }
    const BoundaryDatum& datum = problem.boundary[i == 0 ? 0 : 1];
    if (datum.kind == BoundaryKind::dirichlet)
      system.add(i, i, 1.0);
    else
      copy_row(ops.first, i, 1.0);
    result.rhs[i] = datum.value;
  }
  result.system.patterns = {std::make_shared<dealii::SparsityPattern>()};
  system.build(*result.system.patterns[0], result.system.A);

  // The nodal values against the exact solution; the L2 norm with the particle volumes.
  result.evaluate = [particles, problem, domain](const dealii::Vector<double>& solution) {
    const auto exact = problem.make_exact_solution(domain);
    StaticSolution<1> evaluated;
    for (const double x : particles.position)
      evaluated.coordinates.push_back(at(x));
    evaluated.values.assign(solution.begin(), solution.end());
    evaluated.n_unknowns = particles.size();
    evaluated.spacing = domain.edge_lengths[0] / (particles.size() - 1);
    evaluated.error_max = error_norms::nodal_max(evaluated.coordinates, evaluated.values, *exact);
    evaluated.error_l2 =
        error_norms::weighted_l2(evaluated.coordinates, evaluated.values, particles.volume, *exact);
    return evaluated;
  };
  return result;
}

DerivativeSample<1> ParticleMethod::derivatives(const Domain<1>& domain,
                                                const dealii::Function<1, double>& f,
                                                const unsigned int intervals) const
{
  const double length = domain.edge_lengths[0];
  const ParticleSet particles = settings.make_particles(length, intervals + 1);
  const ParticleOperators ops = operators(particles, length);
  dealii::Vector<double> values(particles.size()), first(particles.size()),
      second(particles.size());
  for (unsigned int j = 0; j < particles.size(); ++j)
    values[j] = f.value(at(particles.position[j]));
  ops.first.vmult(first, values);
  ops.second.vmult(second, values);

  // Interior: two supports from either end, clear of every stencil an end particle is in,
  // also for an iterated D1 D1.
  const double support = create_kernel(settings.kernel)->support_factor();
  DerivativeSample<1> sample;
  for (unsigned int j = 0; j < particles.size(); ++j)
  {
    sample.coordinates.push_back(at(particles.position[j]));
    sample.gradient.push_back({{first[j]}});
    sample.laplacian.push_back(second[j]);
    const double layer = 2 * support * particles.smoothing_length[j];
    const double x = particles.position[j];
    sample.interior.push_back(x >= layer && x <= length - layer);
  }
  return sample;
}
} // namespace sphfem

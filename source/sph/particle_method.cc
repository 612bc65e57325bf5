#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/particles/clipped_lattice.h>
#include <sphfem/particles/mesh_node_particles.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/particle_set.h>
#include <sphfem/solvers/distributed_matrix.h>
#include <sphfem/sph/particle_method.h>

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <optional>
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
      {"graded", ParticleDistribution::graded},
      {"mesh-nodes", ParticleDistribution::mesh_nodes}};
  return names;
}

const SelectionTable<BoundaryTreatment>& boundary_treatment_names()
{
  static const SelectionTable<BoundaryTreatment> names{{"truncated", BoundaryTreatment::truncated},
                                                       {"mirror", BoundaryTreatment::mirror}};
  return names;
}

const std::string graded_on_the_bar_only =
    "entry 'Particle distribution': graded particles exist on the bar only";

/// The ghosts' signs per face of a box: -1 (odd) where `is_held` (u given: fixed or
/// Dirichlet), +1 (even) elsewhere. Other domains have one boundary part and no mirror.
template <int dim, typename Predicate>
std::array<double, 2 * dim> mirror_signs(const Domain<dim>& domain, Predicate is_held)
{
  std::array<double, 2 * dim> sign;
  sign.fill(1.0);
  if (domain.shape == Shape::box)
    for (unsigned int face = 0; face < 2 * dim; ++face)
      sign[face] = is_held(face) ? -1.0 : 1.0;
  return sign;
}

/// The ghosts' signs for the spectrum: odd across the fixed faces.
template <int dim>
std::array<double, 2 * dim> fixed_face_signs(const Domain<dim>& domain)
{
  return mirror_signs<dim>(domain, [&](const unsigned int face) {
    return domain.condition(face) == BoundaryCondition::fixed;
  });
}

/// The rows `owned` of `matrix`, which has no others, as the distributed matrices of a
/// collocation problem (B the identity).
std::shared_ptr<const DistributedMatrixPair>
distributed_rows(const dealii::SparseMatrix<double>& matrix, const dealii::IndexSet& owned)
{
  auto distributed = std::make_shared<DistributedMatrixPair>();
  distributed->owned = owned;
  distribute(matrix, owned, distributed->A);
  distributed->identity_mass = true;
  return distributed;
}
} // namespace

template <int dim>
ParticleSet<dim> ParticleSettings::make_particles(const std::array<double, dim>& edge_lengths,
                                                  const unsigned int n) const
{
  ParticleSet<dim> particles;
  if (distribution == ParticleDistribution::perturbed)
    particles = ParticleSet<dim>::perturbed(edge_lengths, n, perturbation, random_seed);
  else if (distribution == ParticleDistribution::graded)
  {
    if constexpr (dim == 1)
      particles = bar_particles::graded(n, edge_lengths[0], grading_ratio);
    else
      throw InputError(graded_on_the_bar_only);
  }
  else
    particles = ParticleSet<dim>::lattice(edge_lengths, n, half_end_volumes);
  particles.set_smoothing_lengths(smoothing_length_ratio);
  return particles;
}

template <int dim>
void ParticleMethod<dim>::declare_particle_parameters(dealii::ParameterHandler& prm)
{
  declare_entry(prm, "Number of particles",
                dim == 1   ? "101"
                : dim == 2 ? "21"
                           : "11",
                dealii::Patterns::Integer(3),
                "Particles along the bar, or along the first edge of a box, both boundary "
                "particles included; the other edges of a box get as many as keep the spacing. "
                "On an L-shape (odd): along each edge of the cube (-a, a)^d whose lattice is "
                "clipped to the domain; a ball takes 'Mesh resolution'.");
  declare_entry(prm, "Particle distribution", "uniform", distribution_names().pattern(),
                "uniform: the lattice x = (i, j, k) dx (x_j = j L / (N - 1) on the bar); "
                "perturbed: interior particles moved randomly by up to 'Perturbation' of the "
                "spacing in each direction; graded (bar only): spacing growing geometrically from "
                "left to right, the last spacing 'Grading ratio' times the first. On the bar "
                "perturbed and graded particles have the volumes of the midpoints between "
                "neighbours; otherwise every volume is dx^d unless 'Half end volumes' is set. "
                "On an L-shape the lattice points of the closed domain; on a ball those at least "
                "dx/2 inside the sphere, and particles on it at about dx sharing the measure the "
                "others leave (formulas section 9); "
                "mesh-nodes: the nodes of FE_Q('Mesh node degree') on the domain's mesh of "
                "'Mesh resolution', volumes from the Gauss-Lobatto lumped mass, normals from "
                "the boundary faces.");
  declare_entry(prm, "Mesh node degree", "1", dealii::Patterns::Integer(1, 8),
                "mesh-nodes: the degree p of FE_Q(p) whose support points are the particles.");
  declare_entry(prm, "Mesh resolution", "0", dealii::Patterns::Integer(0),
                "mesh-nodes: cells along each edge of a box, along each side of the L-shape's "
                "square (even), or refinements of a ball, as 'Number of elements' of the "
                "elements; 0: 'Number of particles' - 1 (a box or an L-shape). On a ball the "
                "lattice too: the spacing of the mesh refined so often, 2R / (3 2^n).");
  declare_entry(prm, "Half end volumes", "false", dealii::Patterns::Bool(),
                "uniform particles: halve a boundary particle's volume once for each face it "
                "lies on (the trapezoidal weights; the two end particles of the bar); on an "
                "L-shape the part of its cell inside (3/4 at the re-entrant corner in 2D).");
  declare_entry(prm, "Perturbation", "0.3", dealii::Patterns::Double(0.0, 0.45),
                "perturbed particles: the largest move, as a fraction of the spacing.");
  declare_entry(prm, "Grading ratio", "4", PositiveDouble(),
                "graded particles: the last spacing over the first, kept at every number of "
                "particles so that refinement keeps the shape of the distribution.");
  declare_entry(prm, "Random seed", "1", dealii::Patterns::Integer(0),
                "perturbed particles: seed of the random moves, so that a set is reproducible.");
  declare_entry(prm, "Kernel", "cubic-spline", dealii::Patterns::Selection(kernel_names()),
                "Smoothing kernel W (formulas section 2), normalised in the domain's dimension.");
  declare_entry(prm, "Smoothing length ratio", "2", PositiveDouble(),
                "h / dx: each particle's smoothing length is this times its local spacing (the "
                "lattice spacing in 2D and 3D).");
  declare_entry(prm, "Boundary treatment", "truncated", boundary_treatment_names().pattern(),
                "truncated: a neighbourhood is cut by the boundary; free faces replace a "
                "boundary particle's row by n . grad u = 0. mirror: every particle within two "
                "supports of a face is reflected across it as a ghost with u_ghost = -u across "
                "fixed (Dirichlet) faces and +u across free (Neumann) ones, plus the boundary "
                "data's offset 2 g or 2 d g_n in a static problem (the classical SPH treatment); "
                "a particle on free faces then keeps its Laplacian row.");
}

template <int dim>
void ParticleMethod<dim>::parse_parameters(dealii::ParameterHandler& prm)
{
  settings.n_particles = prm.get_integer("Number of particles");
  settings.distribution = distribution_names().value(prm.get("Particle distribution"));
  settings.half_end_volumes = prm.get_bool("Half end volumes");
  settings.perturbation = prm.get_double("Perturbation");
  settings.grading_ratio = prm.get_double("Grading ratio");
  settings.mesh_degree = prm.get_integer("Mesh node degree");
  settings.mesh_resolution = prm.get_integer("Mesh resolution");
  settings.random_seed = prm.get_integer("Random seed");
  settings.kernel = prm.get("Kernel");
  settings.smoothing_length_ratio = prm.get_double("Smoothing length ratio");
  settings.boundary_treatment = boundary_treatment_names().value(prm.get("Boundary treatment"));
  parse_operator_parameters(prm);
}

template <int dim>
bool ParticleMethod<dim>::resolution_is_the_mesh_s(const Domain<dim>& domain) const
{
  return settings.distribution == ParticleDistribution::mesh_nodes || domain.shape == Shape::ball;
}

template <int dim>
void ParticleMethod<dim>::check(const Domain<dim>& domain) const
{
  if (domain.n_components() > 1)
    throw InputError("the particle kinds discretise the scalar wave equation; with 'Equation = " +
                     domain.equation->name() + "' use the fem kind");
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
    if (domain.condition(part) == BoundaryCondition::periodic)
      throw InputError("part '" + domain.boundary_part_name(part) +
                       "' of 'Domain/Boundary' is periodic, which the particle kinds do not "
                       "take (fixed or free parts only); use the fem kind");
  if (domain.shape != Shape::box && settings.boundary_treatment == BoundaryTreatment::mirror)
    throw InputError("entry 'Boundary treatment' = mirror: ghost particles are reflected "
                     "across the flat faces of a box, and this domain is the " +
                     domain.description());
  if (dim > 1 && settings.distribution == ParticleDistribution::graded)
    throw InputError(graded_on_the_bar_only);
  if (settings.mesh_resolution == 0 && domain.shape == Shape::ball)
    throw InputError("entry 'Mesh resolution' = 0: the refinements of a ball must be given");
  check_resolution(domain, resolution(domain),
                   resolution_is_the_mesh_s(domain) && settings.mesh_resolution > 0
                       ? "Mesh resolution"
                       : "Number of particles");
}

template <int dim>
unsigned int ParticleMethod<dim>::resolution(const Domain<dim>& domain) const
{
  if (resolution_is_the_mesh_s(domain) && settings.mesh_resolution > 0)
    return settings.mesh_resolution;
  return settings.n_particles - 1;
}

template <int dim>
void ParticleMethod<dim>::check_resolution(const Domain<dim>& domain,
                                           const unsigned int n,
                                           const std::string& entry) const
{
  if (resolution_is_the_mesh_s(domain))
  {
    domain.check_resolution(n, entry);
    return;
  }
  const std::string given =
      "entry '" + entry + "' = " + std::to_string(entry == "Number of particles" ? n + 1 : n);
  if (domain.shape == Shape::l_shape && n % 2 != 0)
    throw InputError(given + ": the lattice clipped to an L-shape needs an odd number of "
                             "particles along each side, so that the re-entrant faces are "
                             "lattice lines");
  if (domain.shape != Shape::box)
    return;
  const auto counts = ParticleSet<dim>::lattice_counts(domain.edge_lengths, n + 1);
  for (unsigned int k = 1; k < dim; ++k)
    if (counts[k] < 3)
    {
      // The fewest intervals along the first edge that give edge k two of them.
      const unsigned int needed =
          std::ceil(1.5 * domain.edge_lengths[0] / domain.edge_lengths[k] - 1e-12);
      std::ostringstream message;
      message << given << ": the particle spacing " << domain.edge_lengths[0] / n
              << " is more than half of edge " << k + 1 << " of the box (" << domain.edge_lengths[k]
              << "), which would get no interior particle; at least " << needed + 1
              << " particles along the first edge are needed";
      throw InputError(message.str());
    }
}

template <int dim>
std::string ParticleMethod<dim>::description(const Domain<dim>& domain) const
{
  std::ostringstream text;
  text << operator_description() << ", " << settings.kernel
       << ", h = " << settings.smoothing_length_ratio << " dx, ";
  if (settings.distribution == ParticleDistribution::mesh_nodes)
    text << "the nodes of FE_Q(" << settings.mesh_degree << ") at resolution " << resolution(domain)
         << " as";
  else if (dim == 1)
    text << settings.n_particles;
  else if (domain.shape == Shape::l_shape)
    text << settings.n_particles << " per edge of the lattice clipped to the L-shape,";
  else if (domain.shape == Shape::ball)
    text << "the lattice of the mesh at resolution " << resolution(domain)
         << " clipped to the ball,";
  else
  {
    const auto counts = ParticleSet<dim>::lattice_counts(domain.edge_lengths, settings.n_particles);
    for (unsigned int k = 0; k < dim; ++k)
      text << (k == 0 ? "" : " x ") << counts[k];
  }
  text << " " << distribution_names().name(settings.distribution) << " particles";
  if (settings.boundary_treatment == BoundaryTreatment::mirror)
    text << ", mirror boundaries";
  return text.str();
}

template <int dim>
ParticleSet<dim> ParticleMethod<dim>::particles(const Domain<dim>& domain,
                                                const unsigned int intervals) const
{
  if (settings.distribution != ParticleDistribution::mesh_nodes && domain.shape == Shape::box)
    return settings.make_particles<dim>(domain.edge_lengths, intervals + 1);
  if constexpr (dim > 1)
    if (settings.distribution != ParticleDistribution::mesh_nodes)
    {
      ParticleSet<dim> lattice = clipped_lattice(domain, intervals, settings.half_end_volumes);
      if (settings.distribution == ParticleDistribution::perturbed)
        lattice.perturb_interior(settings.perturbation, settings.random_seed);
      lattice.set_smoothing_lengths(settings.smoothing_length_ratio);
      return lattice;
    }
  ParticleSet<dim> nodes = mesh_node_particles(domain, intervals, settings.mesh_degree);
  nodes.set_smoothing_lengths(settings.smoothing_length_ratio);
  return nodes;
}

template <int dim>
std::vector<double>
ParticleMethod<dim>::interior_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx) const
{
  const bool on_a_lattice =
      settings.distribution == ParticleDistribution::uniform ||
      (settings.distribution == ParticleDistribution::mesh_nodes && settings.mesh_degree == 1);
  if (!on_a_lattice)
    throw InputError("its particles are " + distribution_names().name(settings.distribution) +
                     (settings.distribution == ParticleDistribution::mesh_nodes
                          ? " of degree " + std::to_string(settings.mesh_degree)
                          : std::string()) +
                     ", and a symbol exists on a uniform lattice only");
  // m spacings on each side of the centre reach beyond every kernel's support (3 h at most),
  // and a mirror boundary's ghosts stay out of the centre's neighbourhood.
  const unsigned int m = std::ceil(3.0 * settings.smoothing_length_ratio) + 1;
  Domain<dim> box;
  box.edge_lengths.fill(2.0 * m);
  ParticleSet<dim> lattice = ParticleSet<dim>::lattice(box.edge_lengths, 2 * m + 1, false);
  lattice.set_smoothing_lengths(settings.smoothing_length_ratio);
  unsigned int centre = 0;
  for (int k = dim - 1; k >= 0; --k)
    centre = centre * (2 * m + 1) + m;
  const ParticleOperators<dim> ops = operators(lattice, box);
  std::vector<double> symbol;
  for (const auto& k : k_dx)
  {
    double sum = 0.0;
    for (auto entry = ops.laplacian.begin(centre); entry != ops.laplacian.end(centre); ++entry)
      sum += entry->value() *
             std::cos(k * (lattice.position[entry->column()] - lattice.position[centre]));
    symbol.push_back(-sum);
  }
  return symbol;
}

template <int dim>
ParticleOperators<dim> ParticleMethod<dim>::operators(const ParticleSet<dim>& particles,
                                                      const Domain<dim>& domain) const
{
  return assembled(particles, domain, fixed_face_signs(domain)).operators;
}

template <int dim>
ParticleOperators<dim> ParticleMethod<dim>::operators(const ParticleSet<dim>& particles,
                                                      const Domain<dim>& domain,
                                                      const ParticlePartition<dim>& partition) const
{
  return owned_rows(particles, domain, fixed_face_signs(domain), partition).operators;
}

template <int dim>
ParticlePartition<dim> ParticleMethod<dim>::partition(const ParticleSet<dim>& particles) const
{
  if constexpr (dim > 1)
    if (parallel::n_ranks() > 1)
    {
      const double largest_h =
          *std::max_element(particles.smoothing_length.begin(), particles.smoothing_length.end());
      return distribute_particles(
          particles,
          laplacian_reach() * create_kernel(settings.kernel, dim)->support_factor() * largest_h);
    }
  return ParticlePartition<dim>::whole(particles);
}

template <int dim>
typename ParticleMethod<dim>::OwnedRows
ParticleMethod<dim>::owned_rows(const ParticleSet<dim>& particles,
                                const Domain<dim>& domain,
                                const std::array<double, 2 * dim>& face_sign,
                                const ParticlePartition<dim>& partition,
                                const std::vector<GhostOffset>& ghost_offsets) const
{
  // The Laplacian and the x-derivative of each offset's ghost values, at the first n particles
  // of the assembly.
  const auto of_offsets = [&](const Assembled& assembly, const unsigned int n, OwnedRows& rows) {
    for (const GhostOffset& ghost_offset : ghost_offsets)
    {
      dealii::Vector<double> laplacian(n), x_derivative(n);
      if (assembly.extension)
      {
        const dealii::Vector<double> offsets = assembly.extension->ghost_offsets(ghost_offset);
        dealii::Vector<double> product(offsets.size());
        assembly.on_extension.laplacian.vmult(product, offsets);
        for (unsigned int i = 0; i < n; ++i)
          laplacian[i] = product[i];
        assembly.on_extension.gradient[0].vmult(product, offsets);
        for (unsigned int i = 0; i < n; ++i)
          x_derivative[i] = product[i];
      }
      rows.laplacian_of_offsets.push_back(std::move(laplacian));
      rows.x_derivative_of_offsets.push_back(std::move(x_derivative));
    }
  };
  OwnedRows rows;
  if (partition.is_whole())
  {
    Assembled assembly = assembled(particles, domain, face_sign);
    of_offsets(assembly, particles.size(), rows);
    rows.operators = std::move(assembly.operators);
    return rows;
  }

  // Every rank fails together, with the message of the whole set. A rank may own nothing.
  const ParticleSet<dim> local = partition.local_particles(particles);
  std::optional<Assembled> assembly;
  bool failed = false;
  if (!partition.owned.empty())
    try
    {
      assembly.emplace(assembled(local, domain, face_sign));
    }
    catch (const std::exception&)
    {
      failed = true;
    }
  if (partition.spans_ranks)
    failed = dealii::Utilities::MPI::max(failed ? 1u : 0u, MPI_COMM_WORLD) > 0;
  if (failed)
  {
    assembled(particles, domain, face_sign);
    AssertThrow(false, dealii::ExcMessage("the assembly failed on a rank's particles and not "
                                          "on the whole set"));
  }

  // The owned rows, renumbered to the whole set.
  const unsigned int n = particles.size();
  const std::vector<unsigned int> whole_index = partition.local();
  const auto renumbered = [&](const dealii::SparseMatrix<double>& on_local,
                              dealii::SparsityPattern& pattern,
                              dealii::SparseMatrix<double>& whole) {
    SparseRowBuilder builder(n, n);
    for (unsigned int l = 0; l < local.size(); ++l)
      if (!local.is_ghost(l))
      {
        builder.reserve(whole_index[l], on_local.get_row_length(l));
        for (auto entry = on_local.begin(l); entry != on_local.end(l); ++entry)
          builder.add(whole_index[l], whole_index[entry->column()], entry->value());
      }
    builder.build(pattern, whole);
  };
  if (!assembly)
    assembly.emplace();
  for (unsigned int k = 0; k <= dim; ++k)
    rows.operators.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
  for (unsigned int k = 0; k < dim; ++k)
    renumbered(assembly->operators.gradient[k], *rows.operators.patterns[k],
               rows.operators.gradient[k]);
  renumbered(assembly->operators.laplacian, *rows.operators.patterns[dim],
             rows.operators.laplacian);
  OwnedRows local_rows;
  of_offsets(*assembly, local.size(), local_rows);
  const auto to_whole = [&](const std::vector<dealii::Vector<double>>& on_local,
                            std::vector<dealii::Vector<double>>& whole) {
    for (const auto& values : on_local)
    {
      whole.emplace_back(n);
      for (unsigned int l = 0; l < local.size(); ++l)
        if (!local.is_ghost(l))
          whole.back()[whole_index[l]] = values[l];
    }
  };
  to_whole(local_rows.laplacian_of_offsets, rows.laplacian_of_offsets);
  to_whole(local_rows.x_derivative_of_offsets, rows.x_derivative_of_offsets);
  return rows;
}

template <int dim>
typename ParticleMethod<dim>::Assembled
ParticleMethod<dim>::assembled(const ParticleSet<dim>& particles,
                               const Domain<dim>& domain,
                               const std::array<double, 2 * dim>& face_sign) const
{
  const auto kernel = create_kernel(settings.kernel, dim);
  const auto build = [&](const ParticleSet<dim>& set) {
    Assembled result;
    if (settings.boundary_treatment == BoundaryTreatment::truncated)
    {
      result.operators = assemble(set, *kernel);
      return result;
    }
    const double largest_h =
        *std::max_element(set.smoothing_length.begin(), set.smoothing_length.end());
    result.extension = std::make_unique<MirrorExtension<dim>>(
        set, domain.edge_lengths, face_sign, 2 * kernel->support_factor() * largest_h);
    result.on_extension = assemble(result.extension->particles(), *kernel);
    for (unsigned int k = 0; k <= dim; ++k)
      result.operators.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    for (unsigned int k = 0; k < dim; ++k)
      result.extension->fold(result.on_extension.gradient[k], *result.operators.patterns[k],
                             result.operators.gradient[k]);
    result.extension->fold(result.on_extension.laplacian, *result.operators.patterns[dim],
                           result.operators.laplacian);
    return result;
  };
  try
  {
    return build(particles);
  }
  catch (const SingularMomentMatrix& singular)
  {
    // Find the smallest ratio, in steps of 0.05, with which every particle can be solved.
    ParticleSet<dim> larger = particles;
    double ratio = settings.smoothing_length_ratio;
    std::ostringstream advice;
    for (unsigned int step = 1; step <= 200; ++step)
    {
      ratio = std::round(20 * settings.smoothing_length_ratio + step) / 20;
      larger.set_smoothing_lengths(ratio);
      try
      {
        build(larger);
        advice << "; a 'Smoothing length ratio' of " << ratio << " would do";
        break;
      }
      catch (const SingularMomentMatrix&)
      {
      }
    }
    if (advice.str().empty())
      advice << "; no 'Smoothing length ratio' up to " << ratio << " would do: use more particles";
    std::ostringstream message;
    message << singular.what() << " with 'Smoothing length ratio' "
            << settings.smoothing_length_ratio << " and " << particles.size() << " particles"
            << advice.str();
    throw InputError(message.str());
  }
}

namespace
{
/// The row n . G of boundary particle i as (column, value) pairs: in 1D the gradient row itself
/// (u' = 0 and -u' = 0 are one condition, and the bar's Neumann data are u'), otherwise with
/// the outward normal.
template <int dim>
std::vector<std::pair<unsigned int, double>> normal_derivative_row(
    const ParticleOperators<dim>& ops, const ParticleSet<dim>& particles, const unsigned int i)
{
  dealii::Tensor<1, dim> direction;
  if (dim == 1)
    direction[0] = 1.0;
  else
    direction = particles.outward_normal(i);
  std::vector<std::pair<unsigned int, double>> row;
  for (unsigned int k = 0; k < dim; ++k)
    if (direction[k] != 0.0)
      for (auto entry = ops.gradient[k].begin(i); entry != ops.gradient[k].end(i); ++entry)
        row.emplace_back(entry->column(), direction[k] * entry->value());
  return row;
}

/// The datum of boundary particle i's row (n_i . grad u, in 1D u') when du/dn = 1 on boundary
/// part `part`: n_i . n_part for a box face, 1 on a domain with one part.
template <int dim>
double datum_of_unit_normal_derivative(const Domain<dim>& domain,
                                       const ParticleSet<dim>& particles,
                                       const unsigned int i,
                                       const unsigned int part)
{
  if (domain.shape != Shape::box)
    return 1.0;
  const double sign = part % 2 == 0 ? -1.0 : 1.0;
  return dim == 1 ? sign : sign * particles.outward_normal(i)[part / 2];
}

/// Whether a boundary particle lies on a part of the boundary for which `is_held` holds.
template <int dim, typename Predicate>
bool on_part_where(const ParticleSet<dim>& particles, const unsigned int i, Predicate is_held)
{
  for (unsigned int face = 0; face < 2 * dim; ++face)
    if ((particles.faces[i] & (1u << face)) && is_held(face))
      return true;
  return false;
}
} // namespace

template <int dim>
DiscreteProblem<dim> ParticleMethod<dim>::eigenproblem(const Domain<dim>& domain,
                                                       const unsigned int intervals,
                                                       const bool with_strain) const
{
  const ParticleSet<dim> set = particles(domain, intervals);
  const ParticlePartition<dim> share = partition(set);
  const bool mirror = settings.boundary_treatment == BoundaryTreatment::mirror;

  // With mirror boundaries, du/dn = 1 on a free part p moves the ghosts across it by 2 d (d
  // their distance from it): the offsets whose Laplacian is that part's load.
  std::vector<unsigned int> mirrored_parts;
  std::vector<GhostOffset> unit_normal_derivative;
  if (mirror)
    for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
      if (domain.condition(part) == BoundaryCondition::free)
      {
        mirrored_parts.push_back(part);
        unit_normal_derivative.push_back(
            [part, &domain](const unsigned int face, const dealii::Point<dim>& p) {
              if (face != part)
                return 0.0;
              const double foot = face % 2 == 0 ? 0.0 : domain.edge_lengths[face / 2];
              return 2.0 * std::abs(p[face / 2] - foot);
            });
      }
  const OwnedRows owned =
      owned_rows(set, domain, fixed_face_signs(domain), share, unit_normal_derivative);
  const ParticleOperators<dim>& ops = owned.operators;

  // Interior particles stay; a particle on a fixed face drops out; one on free faces only is
  // eliminated through its row n . G u = 0, or with mirror boundaries stays with its
  // Laplacian row.
  std::vector<unsigned int> kept, eliminated;
  for (unsigned int i = 0; i < set.size(); ++i)
    if (!set.on_boundary(i))
      kept.push_back(i);
    else if (!on_part_where(set, i, [&](const unsigned int face) {
               return domain.condition(face) == BoundaryCondition::fixed;
             }))
      (mirror ? kept : eliminated).push_back(i);
  share.sort_by_rank(kept);
  const unsigned int n_kept = kept.size(), n_eliminated = eliminated.size();

  std::vector<int> kept_index(set.size(), -1), eliminated_index(set.size(), -1);
  for (unsigned int k = 0; k < n_kept; ++k)
    kept_index[kept[k]] = k;
  for (unsigned int b = 0; b < n_eliminated; ++b)
    eliminated_index[eliminated[b]] = b;

  // u_B = -G_BB^{-1} G_BK u_K, on the kept particles the boundary rows reach; every rank
  // eliminates with the rows of all the boundary particles.
  std::vector<std::vector<std::pair<unsigned int, double>>> rows(n_eliminated);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    if (share.owns(eliminated[b]))
      rows[b] = normal_derivative_row(ops, set, eliminated[b]);
  if (share.spans_ranks)
  {
    std::vector<MatrixEntry> owned_entries;
    for (unsigned int b = 0; b < n_eliminated; ++b)
      for (const auto& [column, value] : rows[b])
        owned_entries.push_back({b, column, value});
    rows.assign(n_eliminated, {});
    for (const auto& entry : all_gathered(owned_entries))
      rows[entry.row].emplace_back(entry.column, entry.value);
  }
  std::vector<unsigned int> reached;
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (const auto& [column, value] : rows[b])
      if (kept_index[column] >= 0)
        reached.push_back(kept_index[column]);
  std::sort(reached.begin(), reached.end());
  reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
  std::vector<int> reached_index(n_kept, -1);
  for (unsigned int t = 0; t < reached.size(); ++t)
    reached_index[reached[t]] = t;

  dealii::FullMatrix<double> g_bb(n_eliminated, n_eliminated),
      elimination(n_eliminated, reached.size());
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (const auto& [column, value] : rows[b])
    {
      if (eliminated_index[column] >= 0)
        g_bb(b, eliminated_index[column]) += value;
      else if (kept_index[column] >= 0)
        elimination(b, reached_index[kept_index[column]]) -= value;
    }
  if (n_eliminated > 0)
  {
    g_bb.gauss_jordan();
    dealii::FullMatrix<double> product(n_eliminated, reached.size());
    g_bb.mmult(product, elimination);
    elimination = product;
  }

  std::vector<std::vector<std::pair<unsigned int, double>>> elimination_rows(n_eliminated);
  for (unsigned int b = 0; b < n_eliminated; ++b)
    for (unsigned int t = 0; t < reached.size(); ++t)
      if (elimination(b, t) != 0.0)
        elimination_rows[b].emplace_back(reached[t], elimination(b, t));

  // Row i of `op` times `scale` on the kept particles, into row `row` of `builder`: the
  // eliminated values through elimination_rows, the fixed ones zero.
  const auto add_on_kept = [&](SparseRowBuilder& builder, const unsigned int row,
                               const dealii::SparseMatrix<double>& op, const unsigned int i,
                               const double scale) {
    for (auto entry = op.begin(i); entry != op.end(i); ++entry)
    {
      const unsigned int column = entry->column();
      const double value = scale * entry->value();
      if (kept_index[column] >= 0)
        builder.add(row, kept_index[column], value);
      else if (eliminated_index[column] >= 0)
        for (const auto& [l, factor] : elimination_rows[eliminated_index[column]])
          builder.add(row, l, value * factor);
    }
  };
  // Row i of `op` applied to `values` given at the eliminated particles only.
  const auto on_eliminated = [&](const dealii::SparseMatrix<double>& op, const unsigned int i,
                                 const dealii::Vector<double>& values) {
    double sum = 0.0;
    for (auto entry = op.begin(i); entry != op.end(i); ++entry)
      if (eliminated_index[entry->column()] >= 0)
        sum += entry->value() * values[eliminated_index[entry->column()]];
    return sum;
  };

  // A = -(L_KK + L_KB elimination), this rank's rows.
  SparseRowBuilder a(n_kept, n_kept);
  for (unsigned int k = 0; k < n_kept; ++k)
    if (share.owns(kept[k]))
      add_on_kept(a, k, ops.laplacian, kept[k], -1.0);

  DiscreteProblem<dim> problem;
  problem.patterns = {std::make_shared<dealii::SparsityPattern>()};
  a.build(*problem.patterns[0], problem.A);
  if (share.spans_ranks)
  {
    problem.distributed = distributed_rows(problem.A, share.block_of(kept));
    problem.A.clear();
  }
  for (const unsigned int i : kept)
    problem.coordinates.push_back(set.position[i]);
  problem.symmetric = false;
  problem.field_output = make_point_cloud_output<dim>(problem.coordinates);

  // The load of du/dn = 1 on each free part: the eliminated values gain G_BB^-1 d, d the data
  // of their rows n . G u = d, and L_KB carries them to the kept rows (formulas section 10);
  // with mirror boundaries the Laplacian of the ghosts' offsets.
  problem.boundary_load.resize(domain.n_boundary_parts());
  problem.strain_of_boundary_load.resize(domain.n_boundary_parts());
  for (std::size_t m = 0; m < mirrored_parts.size(); ++m)
  {
    dealii::Vector<double>& load = problem.boundary_load[mirrored_parts[m]];
    load.reinit(n_kept);
    for (unsigned int k = 0; k < n_kept; ++k)
      if (share.owns(kept[k]))
        load[k] = owned.laplacian_of_offsets[m][kept[k]];
    if (share.spans_ranks)
      dealii::Utilities::MPI::sum(load, MPI_COMM_WORLD, load);
    else if (with_strain)
      problem.strain_of_boundary_load[mirrored_parts[m]] = owned.x_derivative_of_offsets[m];
  }
  for (unsigned int part = 0; part < problem.boundary_load.size() && !mirror; ++part)
  {
    if (domain.condition(part) != BoundaryCondition::free)
      continue;
    dealii::Vector<double> data(n_eliminated), values(n_eliminated);
    for (unsigned int b = 0; b < n_eliminated; ++b)
      if (set.faces[eliminated[b]] & (1u << part))
        data[b] = datum_of_unit_normal_derivative(domain, set, eliminated[b], part);
    if (n_eliminated > 0)
      g_bb.vmult(values, data);
    dealii::Vector<double>& load = problem.boundary_load[part];
    load.reinit(n_kept);
    for (unsigned int k = 0; k < n_kept; ++k)
      if (share.owns(kept[k]))
        load[k] = on_eliminated(ops.laplacian, kept[k], values);
    if (share.spans_ranks)
      dealii::Utilities::MPI::sum(load, MPI_COMM_WORLD, load);
    else if (with_strain)
    {
      dealii::Vector<double>& strain = problem.strain_of_boundary_load[part];
      strain.reinit(set.size());
      for (unsigned int i = 0; i < set.size(); ++i)
        strain[i] = on_eliminated(ops.gradient[0], i, values);
    }
  }

  // The strain at every particle from its gradient row, the eliminated values through
  // elimination_rows and the fixed ones zero.
  if (with_strain && !share.spans_ranks)
  {
    SparseRowBuilder strain(set.size(), n_kept);
    for (unsigned int i = 0; i < set.size(); ++i)
      add_on_kept(strain, i, ops.gradient[0], i, 1.0);
    problem.patterns.push_back(std::make_shared<dealii::SparsityPattern>());
    strain.build(*problem.patterns.back(), problem.strain);
    problem.strain_points = set.position;
  }
  return problem;
}

template <int dim>
StaticSystem<dim> ParticleMethod<dim>::static_system(const Domain<dim>& domain,
                                                     const StaticProblem<dim>& problem,
                                                     const unsigned int intervals) const
{
  const ParticleSet<dim> set = particles(domain, intervals);
  const auto load = problem.make_load(domain);
  const auto exact = problem.make_exact_solution(domain);
  const auto exact_gradient = problem.make_exact_gradient(domain);
  const unsigned int n = set.size();
  const auto is_dirichlet = [&](const unsigned int face) {
    return problem.boundary[face].kind == BoundaryKind::dirichlet;
  };
  const ParticlePartition<dim> share = partition(set);

  // Mirror boundaries: the ghosts' offsets from the boundary data, 2 g at the foot of a
  // Dirichlet face, 2 d g_n at distance d from a Neumann one (g_n the outward normal
  // derivative; on the bar the data are u'), and what they add to L u at every particle.
  const auto offset = [&](const unsigned int face, const dealii::Point<dim>& p) {
    const unsigned int k = face / 2;
    const double outward = face % 2 == 0 ? -1.0 : 1.0;
    dealii::Point<dim> foot = p;
    foot[k] = face % 2 == 0 ? 0.0 : domain.edge_lengths[k];
    if (is_dirichlet(face))
      return 2.0 * (dim == 1 ? problem.boundary[face].value : exact->value(foot));
    const double normal_derivative =
        outward * (dim == 1 ? problem.boundary[face].value : exact_gradient->value(foot, k));
    return 2.0 * std::abs(p[k] - foot[k]) * normal_derivative;
  };
  const bool mirror = settings.boundary_treatment == BoundaryTreatment::mirror;
  const OwnedRows owned =
      owned_rows(set, domain, mirror_signs<dim>(domain, is_dirichlet), share, {offset});
  const ParticleOperators<dim>& ops = owned.operators;

  // One unknown per particle, numbered rank by rank.
  std::vector<unsigned int> order(n), unknown(n);
  std::iota(order.begin(), order.end(), 0u);
  share.sort_by_rank(order);
  for (unsigned int u = 0; u < n; ++u)
    unknown[order[u]] = u;

  SparseRowBuilder system(n, n);
  StaticSystem<dim> result;
  result.rhs.reinit(n);
  for (const unsigned int i : share.owned)
  {
    const unsigned int row = unknown[i];
    const bool dirichlet = set.on_boundary(i) && on_part_where(set, i, is_dirichlet);
    if (!set.on_boundary(i) || (mirror && !dirichlet))
    {
      for (auto entry = ops.laplacian.begin(i); entry != ops.laplacian.end(i); ++entry)
        system.add(row, unknown[entry->column()], domain.tension * entry->value());
      result.rhs[row] =
          -load->value(set.position[i]) - domain.tension * owned.laplacian_of_offsets[0][i];
      continue;
    }
    if (dirichlet)
      system.add(row, row, 1.0);
    else
      for (const auto& [column, value] : normal_derivative_row(ops, set, i))
        system.add(row, unknown[column], value);
    if constexpr (dim == 1)
      result.rhs[row] = problem.boundary[set.faces[i] & 1u ? 0 : 1].value;
    else if (dirichlet)
      result.rhs[row] = exact->value(set.position[i]);
    else
    {
      const dealii::Tensor<1, dim> normal = set.outward_normal(i);
      for (unsigned int k = 0; k < dim; ++k)
        result.rhs[row] += normal[k] * exact_gradient->value(set.position[i], k);
    }
  }
  result.system.patterns = {std::make_shared<dealii::SparsityPattern>()};
  system.build(*result.system.patterns[0], result.system.A);
  if (share.spans_ranks)
  {
    dealii::Utilities::MPI::sum(result.rhs, MPI_COMM_WORLD, result.rhs);
    result.system.distributed = distributed_rows(result.system.A, share.block_of(order));
    result.system.A.clear();
  }

  // The values at the particles against the exact solution; the L2 norm with the volumes.
  result.evaluate = [set, problem, domain, unknown](const dealii::Vector<double>& solution) {
    const auto exact = problem.make_exact_solution(domain);
    StaticSolution<dim> evaluated;
    evaluated.coordinates = set.position;
    for (const unsigned int u : unknown)
      evaluated.values.push_back(solution[u]);
    evaluated.n_unknowns = set.size();
    evaluated.spacing = set.spacing[0];
    evaluated.field_output = make_point_cloud_output<dim>(set.position);
    evaluated.error_max = error_norms::nodal_max(evaluated.coordinates, evaluated.values, *exact);
    evaluated.error_l2 =
        error_norms::weighted_l2(evaluated.coordinates, evaluated.values, set.volume, *exact);
    return evaluated;
  };
  return result;
}

template <int dim>
DerivativeSample<dim> ParticleMethod<dim>::derivatives(const Domain<dim>& domain,
                                                       const dealii::Function<dim, double>& f,
                                                       const unsigned int intervals) const
{
  const ParticleSet<dim> set = particles(domain, intervals);
  const ParticleOperators<dim> ops = operators(set, domain);
  const unsigned int n = set.size();
  dealii::Vector<double> values(n), laplacian(n);
  std::array<dealii::Vector<double>, dim> gradient;
  for (unsigned int j = 0; j < n; ++j)
    values[j] = f.value(set.position[j]);
  for (unsigned int k = 0; k < dim; ++k)
  {
    gradient[k].reinit(n);
    ops.gradient[k].vmult(gradient[k], values);
  }
  ops.laplacian.vmult(laplacian, values);

  // Interior: two supports from every face, clear of every stencil a boundary particle is
  // in, also for an iterated Laplacian.
  const double support = create_kernel(settings.kernel, dim)->support_factor();
  std::vector<unsigned int> boundary;
  for (unsigned int b = 0; b < n; ++b)
    if (set.on_boundary(b))
      boundary.push_back(b);
  DerivativeSample<dim> sample;
  for (unsigned int j = 0; j < n; ++j)
  {
    sample.coordinates.push_back(set.position[j]);
    std::array<double, dim> g;
    for (unsigned int k = 0; k < dim; ++k)
      g[k] = gradient[k][j];
    sample.gradient.push_back(g);
    sample.laplacian.push_back(laplacian[j]);
    const double layer = 2 * support * set.smoothing_length[j];
    bool interior = true;
    if (domain.shape == Shape::box)
      for (unsigned int k = 0; k < dim; ++k)
        interior = interior && set.position[j][k] >= layer &&
                   set.position[j][k] <= domain.edge_lengths[k] - layer;
    else
      for (auto b = boundary.begin(); b != boundary.end() && interior; ++b)
        interior = set.position[j].distance(set.position[*b]) >= layer;
    sample.interior.push_back(interior);
  }
  return sample;
}

template ParticleSet<1> ParticleSettings::make_particles<1>(const std::array<double, 1>&,
                                                            unsigned int) const;
template ParticleSet<2> ParticleSettings::make_particles<2>(const std::array<double, 2>&,
                                                            unsigned int) const;
template ParticleSet<3> ParticleSettings::make_particles<3>(const std::array<double, 3>&,
                                                            unsigned int) const;
template class ParticleMethod<1>;
template class ParticleMethod<2>;
template class ParticleMethod<3>;
} // namespace sphfem

#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/method.h>
#include <sphfem/core/number_text.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/parameter_declaration.h>
#include <sphfem/core/selection_table.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/kernels/kernel.h>
#include <sphfem/output/point_cloud_output.h>
#include <sphfem/particles/clipped_lattice.h>
#include <sphfem/particles/mesh_node_particles.h>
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

#include "mirror_signs.h"

namespace sphfem
{
using mirror::fixed_face_signs;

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

const SelectionTable<ElasticForm>& elastic_form_names()
{
  static const SelectionTable<ElasticForm> names{
      {"nested", ElasticForm::nested},
      {"nested-difference", ElasticForm::nested_difference},
      {"non-nested", ElasticForm::non_nested},
      {"direct", ElasticForm::direct}};
  return names;
}

const SelectionTable<LagrangianForm>& lagrangian_form_names()
{
  static const SelectionTable<LagrangianForm> names{{"total", LagrangianForm::total},
                                                    {"updated", LagrangianForm::updated}};
  return names;
}

const SelectionTable<StressRate>& stress_rate_names()
{
  static const SelectionTable<StressRate> names{{"truesdell", StressRate::truesdell},
                                                {"jaumann", StressRate::jaumann}};
  return names;
}

const std::string graded_on_the_bar_only =
    "entry 'Particle distribution': graded particles exist on the bar only";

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
                "particles included; the other edges of a box get as many as keep the spacing "
                "(across a periodic pair of faces those of the upper face, images of the "
                "lower face's, drop out). "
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
                "a particle on free faces then keeps its Laplacian row. For a displacement "
                "the ghosts across a fixed face are odd in every component, across a roller "
                "odd in the normal component and even in the others; free faces get none.");
  declare_entry(prm, "Elastic form", "nested", elastic_form_names().pattern(),
                "With 'Equation = elasticity', how the kind's gradient G discretises div "
                "sigma (formulas section 14). nested: the strain energy sum_i V_i eps_i : C : "
                "eps_i, eps from G, varied (K = G^T V C G, mass V; Libersky and Petschek's "
                "sum form with the classical gradient, total Lagrangian SPH with the corrected "
                "one of cspm); nested-difference: G applied to the stresses in difference "
                "form, -G C G; non-nested: mu lap u by the kind's own Laplacian (Brookshaw's "
                "for sph-brookshaw, as SPHinXsys) plus (lambda + mu) grad div u nested in "
                "difference form, for an isotropic material; direct: div sigma = C : hess u from "
                "the kind's corrected second derivatives (kinds fpm, rkpm with the quadratic "
                "basis, mfpm, mfpm-corrected and projection), mass the identity. A particle on "
                "a fixed face drops out, the normal component of one on a roller face too; free "
                "faces are left as they are, except by the direct form, which eliminates the "
                "free components of a particle on a free face (or, truncated, a roller face) "
                "through its traction rows sigma . n = 0, n the outward normal (at an edge or "
                "a corner the normalised sum of its faces').");
  declare_entry(prm, "Lagrangian form", "total", lagrangian_form_names().pattern(),
                "With a nested 'Elastic form' and 'Pre-stress' in subsection 'Equation "
                "elasticity': how the particles are linearised about sigma_0 (formulas section "
                "14). total: the kernel stays on the reference positions and the stress is "
                "P = F S, which adds the geometric stiffness G^T V (sigma_0 x I) G and converges "
                "to the pre-stressed continuum. updated: the kernel moves with the particles "
                "and the density with it (Gray, Monaghan and Swift 2001, stress sigma_i / "
                "rho_i^2 + sigma_j / rho_j^2, the Truesdell rate), which adds 2 sigma_0 . "
                "H(W) of the pairs' relative displacement: the tensile instability of Swegle, "
                "Hicks and Attaway (1995). The classical kernel gradient only (kinds "
                "sph-classical and sph-brookshaw). Without a pre-stress both are the nested form.");
  declare_entry(prm, "Stress rate", "truesdell", stress_rate_names().pattern(),
                "With 'Lagrangian form = updated': the objective rate the stress is integrated "
                "with (formulas section 14). truesdell: sigma' = C : D + L sigma + sigma L^T - "
                "tr(L) sigma, whose long waves are the pre-stressed continuum of the exact "
                "spectra; jaumann: sigma' = C : D + W sigma - sigma W (W the spin), as many SPH "
                "solid codes integrate it, whose long waves are another continuum: a shear wave "
                "along a uniaxial stress gains half of (k . sigma_0 . k), a pressure wave nothing, "
                "and a hydrostatic stress changes no wave.");
  declare_entry(prm, "Artificial stress", "0", dealii::Patterns::Double(0.0),
                "With 'Lagrangian form = updated': epsilon of Monaghan's artificial stress "
                "(JCP 159, 2000; Gray, Monaghan and Swift 2001 use 0.3), a pair force (R_a + "
                "R_b) f_ab^n grad_a W_ab with rho^2 R = -epsilon times the tensile principal "
                "part of sigma_0, f_ab = W_ab / W(dx) and dx the spacing the smoothing length is "
                "made of; linearised with R frozen at the pre-stress, as in his stability "
                "analysis (formulas section 14). 0: none.");
  declare_entry(prm, "Artificial stress exponent", "4", PositiveDouble(),
                "n of the artificial stress's f_ab^n.");
  declare_entry(prm, "Hourglass control", "0", dealii::Patterns::Double(0.0),
                "With a nested 'Elastic form': alpha of Ganzenmueller's penalty (CMAME 286, "
                "2015; LAMMPS smd/tlsph, TrixiParticles), linearised: each pair (a, b) within "
                "the support pulls its relative displacement towards what the gradient "
                "predicts, with the force alpha E V_a V_b W_ab / |X_ab|^2 along X_ab "
                "(formulas section 14); 0: none. Makes the operator non-symmetric where "
                "neighbourhoods are incomplete.");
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
  settings.elastic_form = elastic_form_names().value(prm.get("Elastic form"));
  settings.hourglass_control = prm.get_double("Hourglass control");
  settings.lagrangian_form = lagrangian_form_names().value(prm.get("Lagrangian form"));
  settings.stress_rate = stress_rate_names().value(prm.get("Stress rate"));
  settings.artificial_stress = prm.get_double("Artificial stress");
  settings.artificial_stress_exponent = prm.get_double("Artificial stress exponent");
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
  if (domain.n_components() == 1 && settings.elastic_form != ElasticForm::nested)
    throw InputError("entry 'Elastic form' = " + elastic_form_names().name(settings.elastic_form) +
                     ": the form of div sigma of a displacement, and 'Equation = " +
                     domain.equation->name() + "' has a scalar field");
  if (domain.n_components() == 1 && settings.hourglass_control > 0.0)
    throw InputError("entry 'Hourglass control' = " + printed(settings.hourglass_control) +
                     ": the penalty acts on a displacement, and 'Equation = " +
                     domain.equation->name() + "' has a scalar field");
  if (!domain.equation->is_displacement() &&
      (settings.lagrangian_form != LagrangianForm::total || settings.artificial_stress > 0.0 ||
       settings.stress_rate != StressRate::truesdell))
    throw InputError(std::string("entry '") +
                     (settings.artificial_stress > 0.0                    ? "Artificial stress"
                      : settings.lagrangian_form != LagrangianForm::total ? "Lagrangian form"
                                                                          : "Stress rate") +
                     "' linearises a solid about its pre-stress, and 'Equation = " +
                     domain.equation->name() + "' has a scalar field");
  if (domain.n_components() > 1)
  {
    const std::string vector_field =
        "with 'Equation = " + domain.equation->name() + "' the particle kinds ";
    if (settings.lagrangian_form == LagrangianForm::updated &&
        (settings.elastic_form != ElasticForm::nested || !has_kernel_gradient()))
      throw InputError(
          "entry 'Lagrangian form' = updated is linearised for the nested sum form "
          "on the classical kernel gradient (kinds sph-classical and sph-brookshaw), where "
          "the kernel's motion is all that moves; this is the " +
          description(domain));
    if (settings.stress_rate != StressRate::truesdell &&
        settings.lagrangian_form != LagrangianForm::updated)
      throw InputError("entry 'Stress rate' = " + stress_rate_names().name(settings.stress_rate) +
                       ": the rate of the updated-Lagrangian form; set 'Lagrangian form = "
                       "updated'");
    if (settings.artificial_stress > 0.0 && settings.lagrangian_form != LagrangianForm::updated)
      throw InputError("entry 'Artificial stress' = " + printed(settings.artificial_stress) +
                       ": it counters the tensile instability of the updated-Lagrangian form; "
                       "set 'Lagrangian form = updated'");
    if (settings.hourglass_control > 0.0 && (settings.elastic_form == ElasticForm::non_nested ||
                                             settings.elastic_form == ElasticForm::direct))
      throw InputError("entry 'Hourglass control' = " + printed(settings.hourglass_control) +
                       ": the " + elastic_form_names().name(settings.elastic_form) +
                       " form has no zero-energy modes to control; set it for a nested 'Elastic "
                       "form'");
    if (settings.elastic_form == ElasticForm::direct && !has_hessian())
      throw InputError("entry 'Elastic form' = direct takes every second derivative from a "
                       "moment system, and the " +
                       operator_description() +
                       " solves none (the kinds fpm, rkpm with the quadratic basis, mfpm, "
                       "mfpm-corrected and projection do)");
    if (domain.shape != Shape::box)
      for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
        if (domain.condition(part) == BoundaryCondition::roller)
          throw InputError(vector_field +
                           "take rollers on the faces of a box only, where the "
                           "normal component is a coordinate, and part '" +
                           domain.boundary_part_name(part) + "' of 'Domain/Boundary' of the " +
                           domain.description() + " is a roller");
  }
  for (unsigned int part = 0; part < domain.n_boundary_parts(); ++part)
    if (domain.condition(part) == BoundaryCondition::periodic)
    {
      const std::string periodic_part =
          "part '" + domain.boundary_part_name(part) + "' of 'Domain/Boundary' is periodic, ";
      if (settings.distribution != ParticleDistribution::uniform)
        throw InputError(periodic_part +
                         "which the particle kinds take on a uniform lattice "
                         "only, and 'Particle distribution' is " +
                         distribution_names().name(settings.distribution));
      if (parallel::n_ranks() > 1)
        throw InputError(periodic_part + "which the particle kinds take on one MPI rank only; "
                                         "use the fem kind under mpirun");
    }
  if (domain.shape != Shape::box && settings.boundary_treatment == BoundaryTreatment::mirror)
    throw InputError("entry 'Boundary treatment' = mirror: ghost particles are reflected "
                     "across the flat faces of a box, and this domain is the " +
                     domain.description());
  if (dim > 1 && settings.distribution == ParticleDistribution::graded)
    throw InputError(graded_on_the_bar_only);
  // A support many times the body's size makes every particle every other's neighbour and,
  // far enough, a kernel that underflows to zero: no operator left to study.
  const unsigned int intervals = std::max(resolution(domain), 1u);
  const double support_factor = create_kernel(settings.kernel, dim)->support_factor();
  if (!(support_factor * settings.smoothing_length_ratio <= 10.0 * intervals))
  {
    std::ostringstream message;
    message << "entry 'Smoothing length ratio' = " << settings.smoothing_length_ratio
            << ": the kernel's support, " << support_factor
            << " smoothing lengths, reaches more than ten times across the " << intervals
            << " particle spacings of the body";
    throw InputError(message.str());
  }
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
  // A periodic image comes from within one edge: the layer the images fill must be shorter
  // than the edge. A lattice particle's smoothing length is the ratio times the largest
  // spacing.
  const auto periodic = mirror::periodic_axes(domain);
  double largest_spacing = 0.0;
  for (unsigned int k = 0; k < dim; ++k)
    largest_spacing = std::max(largest_spacing, domain.edge_lengths[k] / (counts[k] - 1));
  const double layer = mirror::ghost_layer(create_kernel(settings.kernel, dim)->support_factor(),
                                           settings.smoothing_length_ratio * largest_spacing);
  for (unsigned int k = 0; k < dim; ++k)
    if (periodic[k] && !(layer < domain.edge_lengths[k]))
    {
      std::ostringstream message;
      message << given << ": the periodic edge " << k + 1 << " of the box ("
              << domain.edge_lengths[k] << ") is not longer than two kernel supports (" << layer
              << " with 'Smoothing length ratio' " << settings.smoothing_length_ratio
              << "), from within which its images come; use more particles or a smaller ratio";
      throw InputError(message.str());
    }
}

template <int dim>
std::string ParticleMethod<dim>::description(const Domain<dim>& domain) const
{
  std::ostringstream text;
  if (domain.n_components() > 1)
  {
    if (settings.elastic_form == ElasticForm::non_nested)
      text << "non-nested: the " << operator_description() << " Laplacian and grad div on its "
           << "gradient";
    else if (settings.elastic_form == ElasticForm::direct)
      text << "direct: C : hess u from the " << operator_description()
           << " second derivatives, traction rows on free faces";
    else
      text << (settings.elastic_form == ElasticForm::nested ? "nested sum form"
                                                            : "nested difference form")
           << " on the " << gradient_description() << " gradient";
    if (settings.hourglass_control > 0.0)
      text << " with hourglass control alpha = " << settings.hourglass_control;
    if (settings.artificial_stress > 0.0)
      text << " with artificial stress epsilon = " << settings.artificial_stress
           << ", n = " << settings.artificial_stress_exponent;
    if (domain.equation->prestressed())
      text << (settings.lagrangian_form == LagrangianForm::total
                   ? ", total Lagrangian about the pre-stress"
               : settings.stress_rate == StressRate::jaumann
                   ? ", updated Lagrangian with the Jaumann rate about the pre-stress"
                   : ", updated Lagrangian about the pre-stress");
  }
  else
    text << operator_description();
  text << ", " << settings.kernel << ", h = " << settings.smoothing_length_ratio << " dx, ";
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
  {
    ParticleSet<dim> lattice = settings.make_particles<dim>(domain.edge_lengths, intervals + 1);
    lattice.make_periodic(mirror::periodic_axes(domain), settings.half_end_volumes);
    return lattice;
  }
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

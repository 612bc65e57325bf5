#pragma once

#include <sphfem/core/interior_symbol.h>
#include <sphfem/core/method.h>
#include <sphfem/particles/mirror_particles.h>
#include <sphfem/particles/particle_partition.h>
#include <sphfem/sph/particle_operators.h>

#include <functional>
#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
class Kernel;

/// How a neighbourhood meets the boundary of the box.
enum class BoundaryTreatment
{
  truncated, ///< cut by the boundary
  mirror     ///< completed by ghost particles reflected across the faces (MirrorExtension)
};

/// How the particles are laid out in the box.
enum class ParticleDistribution
{
  uniform,
  perturbed,
  graded,
  mesh_nodes ///< the nodes of FE_Q(p) on the domain's mesh
};

/// How a particle kind discretises elasticity, div sigma(grad u), from its gradient G
/// (formulas section 14).
enum class ElasticForm
{
  /// The strain energy sum_i V_i eps_i : C : eps_i with eps_i from G, varied: K = G^T V C G and
  /// the mass V. With the classical gradient this is Libersky and Petschek's
  /// sum_j V_j (sigma_i + sigma_j) . grad_i W_ij, with the corrected one total Lagrangian SPH.
  nested,
  /// div sigma_i by G applied to the stresses, in difference form: -G C G, mass the identity.
  nested_difference,
  /// mu lap u by the kind's own Laplacian and (lambda + mu) grad div u nested in difference
  /// form, as SPHinXsys' solids with Brookshaw's Laplacian: no zero-energy short waves.
  non_nested,
  /// div sigma = C : hess u from the kind's corrected second derivatives (FPM, RKPM, MFPM and
  /// the projections), with the traction rows sigma . n = 0 eliminating the free surfaces.
  direct
};

/// How a nested form is linearised about a pre-stress sigma_0 (formulas section 14).
enum class LagrangianForm
{
  /// The kernel on the reference positions, P = F S: the geometric stiffness alone.
  total,
  /// The kernel and the density following the particles (Gray, Monaghan and Swift 2001): the
  /// kernel's Hessian enters, the origin of the tensile instability.
  updated
};

/// The objective stress rate of the updated-Lagrangian form (formulas section 14).
enum class StressRate
{
  /// sigma' = C : D + L sigma + sigma L^T - tr(L) sigma: the long waves are the pre-stressed
  /// continuum of St Venant-Kirchhoff that the exact spectra hold.
  truesdell,
  /// sigma' = C : D + W sigma - sigma W, W the spin, as many SPH solid codes integrate it:
  /// another continuum.
  jaumann
};

struct ParticleSettings
{
  unsigned int n_particles = 101;
  ParticleDistribution distribution = ParticleDistribution::uniform;
  bool half_end_volumes = false;
  double perturbation = 0.3;
  double grading_ratio = 4.0;
  unsigned int mesh_degree = 1;
  /// Cells per edge (refinements of a ball) of the mesh of mesh-node particles; 0: the
  /// lattice's intervals.
  unsigned int mesh_resolution = 0;
  unsigned int random_seed = 1;
  std::string kernel = "cubic-spline";
  double smoothing_length_ratio = 2.0;
  BoundaryTreatment boundary_treatment = BoundaryTreatment::truncated;
  ElasticForm elastic_form = ElasticForm::nested;
  /// alpha of Ganzenmueller's hourglass penalty on a nested form; 0: none.
  double hourglass_control = 0.0;
  LagrangianForm lagrangian_form = LagrangianForm::total;
  StressRate stress_rate = StressRate::truesdell;
  /// epsilon and n of Monaghan's artificial stress on the updated form; epsilon 0: none.
  double artificial_stress = 0.0;
  double artificial_stress_exponent = 4.0;

  /// `n` particles along the first edge of the box with these edge lengths, with their
  /// smoothing lengths.
  template <int dim>
  ParticleSet<dim> make_particles(const std::array<double, dim>& edge_lengths,
                                  unsigned int n) const;
};

/// What every particle (collocation) kind shares: the particle set, the kernel, and the use of
/// its gradient G and Laplacian L in the harness (formulas sections 4 and 9):
/// - spectrum: A = -L on the free particles; a particle on a fixed face drops out, one on free
///   faces only is eliminated through its row n . G u = 0 (u' = 0 at a free end of the bar).
///   B is the identity.
/// - static problem: T (L u)_i = -f(x_i) at the interior particles, u_b = g (dirichlet) or
///   (n . G u)_b = g (neumann; in 1D (G u)_b = u') at the boundary, solved directly.
/// With mirror boundaries the operators are those of the set extended by ghosts (odd across
/// fixed or Dirichlet faces, even across free or Neumann ones, offset by the boundary data in
/// the static problem), and a particle on free faces only keeps its Laplacian row: the ghosts
/// impose the condition.
/// A kind derives from it, declares its own entries after declare_particle_parameters() (a
/// kind without entries of its own inherits both declaring and reading them) and builds its
/// operators in assemble(). On the L-shape and the ball the particles are a clipped lattice
/// or mesh nodes.
template <int dim>
class ParticleMethod : public Method<dim>, public InteriorSymbol<dim>
{
public:
  static void declare_particle_parameters(dealii::ParameterHandler& prm);
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
  }

  void parse_parameters(dealii::ParameterHandler& prm) override;
  void check(const Domain<dim>& domain) const override;
  /// The nested forms of elasticity linearise about a pre-stress.
  bool takes_prestress() const override { return settings.elastic_form == ElasticForm::nested; }
  /// Every edge of the box gets at least three particles, one of them interior.
  void check_resolution(const Domain<dim>& domain,
                        unsigned int n,
                        const std::string& entry) const override;
  std::string description(const Domain<dim>& domain) const override;
  /// The lattice's intervals along the first edge, or the mesh resolution of mesh nodes.
  unsigned int resolution(const Domain<dim>&) const override;
  DiscreteProblem<dim> eigenproblem(const Domain<dim>& domain,
                                    unsigned int intervals,
                                    bool with_strain = false) const override;
  StaticSystem<dim> static_system(const Domain<dim>& domain,
                                  const StaticProblem<dim>& problem,
                                  unsigned int intervals) const override;
  DerivativeSample<dim> derivatives(const Domain<dim>& domain,
                                    const dealii::Function<dim, double>& f,
                                    unsigned int intervals) const override;

  /// The Laplacian row of the centre particle of a lattice of spacing 1 wide enough for its
  /// whole neighbourhood, applied to cos(k . r): sum_j L_ij cos(k . (x_j - x_i)), negated.
  std::vector<double>
  interior_symbol(const std::vector<dealii::Tensor<1, dim>>& k_dx) const override;

  /// The particles of `intervals` + 1 per first edge of the domain's box, the lattice of the
  /// spacing of resolution `intervals` clipped to an L-shape or a ball, or the nodes of the
  /// mesh of resolution `intervals`.
  ParticleSet<dim> particles(const Domain<dim>& domain, unsigned int intervals) const;

  /// The operators on `particles` of `domain`, truncated or, with mirror boundaries, folded
  /// from the extension by ghosts with the signs of the domain's free and fixed faces. A
  /// singular moment matrix becomes an InputError that names the particle and the smallest
  /// smoothing length ratio with which every moment matrix of this particle distribution can
  /// be solved.
  ParticleOperators<dim> operators(const ParticleSet<dim>& particles,
                                   const Domain<dim>& domain) const;

  /// The rows of operators(particles, domain) for the particles `partition` gives this rank,
  /// the others empty, assembled on those and their ghosts alone.
  ParticleOperators<dim> operators(const ParticleSet<dim>& particles,
                                   const Domain<dim>& domain,
                                   const ParticlePartition<dim>& partition) const;

  /// How `particles` are shared among the MPI ranks for assembly: in 2D and 3D under MPI
  /// distributed, with ghosts as far as the kind's Laplacian rows reach (mirror images of
  /// particles are never nearer than the particles themselves); otherwise the whole set on
  /// every rank.
  ParticlePartition<dim> partition(const ParticleSet<dim>& particles) const;

  const ParticleSettings& particle_settings() const { return settings; }

protected:
  /// The kind's own entries; `prm` is in the configuration's subsection.
  virtual void parse_operator_parameters(dealii::ParameterHandler&) {}
  /// e.g. "mfpm-corrected (third-order)".
  virtual std::string operator_description() const = 0;
  /// The kind's gradient alone, which is all that the nested forms of elasticity take of it;
  /// by default operator_description().
  virtual std::string gradient_description() const { return operator_description(); }
  /// Whether the gradient is the classical one, G_i u = sum_j V_j (u_j - u_i) grad_i W_ij,
  /// which the updated-Lagrangian linearisation moves with the particles.
  virtual bool has_kernel_gradient() const { return false; }
  /// Whether the kind's moment system yields every second derivative, which the direct form
  /// of elasticity takes.
  virtual bool has_hessian() const { return false; }
  /// Whether assemble() is to give the Hessian rows too: for the direct form.
  bool assembles_hessian() const { return settings.elastic_form == ElasticForm::direct; }
  virtual ParticleOperators<dim> assemble(const ParticleSet<dim>& particles,
                                          const Kernel& kernel) const = 0;
  /// The gradient rows, which is all that the nested forms of elasticity take; the Laplacian
  /// possibly empty. By default assemble()'s.
  virtual ParticleOperators<dim> assemble_gradient(const ParticleSet<dim>& particles,
                                                   const Kernel& kernel) const
  {
    return assemble(particles, kernel);
  }
  /// How many supports away the particles are that a Laplacian row takes: 1, or 2 for the
  /// divergence of a gradient.
  virtual unsigned int laplacian_reach() const { return 1; }

private:
  /// The operators on `particles` and, with mirror boundaries, the extension by ghosts whose
  /// signs are `face_sign` with the operators on it; `gradient_only`: the gradient alone
  /// (assemble_gradient()), the Laplacian possibly empty and not folded. Without
  /// `fold_onto_particles` an extension's operators are not folded and `operators` stays
  /// empty: the elastic forms apply each displacement component's ghost signs themselves.
  struct Assembled
  {
    ParticleOperators<dim> operators;
    std::unique_ptr<MirrorExtension<dim>> extension;
    ParticleOperators<dim> on_extension;
  };
  Assembled assembled(const ParticleSet<dim>& particles,
                      const Domain<dim>& domain,
                      const std::array<double, 2 * dim>& face_sign,
                      bool gradient_only = false,
                      bool fold_onto_particles = true) const;

  /// What a ghost across face f of a point p adds to its value through boundary data
  /// (MirrorExtension::ghost_offsets).
  using GhostOffset = std::function<double(unsigned int, const dealii::Point<dim>&)>;

  /// The rows of the particles `partition` gives this rank, in the numbering of the whole
  /// set, and with mirror boundaries, for each of `ghost_offsets`, the Laplacian and the
  /// x-derivative of the ghosts' offsets at them (zero without mirror boundaries). A singular
  /// moment matrix on any rank is reported by every rank as on the whole set.
  struct OwnedRows
  {
    ParticleOperators<dim> operators;
    std::vector<dealii::Vector<double>> laplacian_of_offsets;
    std::vector<dealii::Vector<double>> x_derivative_of_offsets;
  };
  OwnedRows owned_rows(const ParticleSet<dim>& particles,
                       const Domain<dim>& domain,
                       const std::array<double, 2 * dim>& face_sign,
                       const ParticlePartition<dim>& partition,
                       const std::vector<GhostOffset>& ghost_offsets = {}) const;

  /// The eigenproblem of a displacement (Equation elasticity): `settings.elastic_form` on the
  /// particles' gradient, each component mirrored with its own signs; `with_strain`: also the
  /// strain du_x/dx at every particle.
  DiscreteProblem<dim>
  elastic_eigenproblem(const Domain<dim>& domain, unsigned int intervals, bool with_strain) const;

  /// The direct form's eigenproblem (ElasticForm::direct), on the operators `assembly` of
  /// `set` gave.
  DiscreteProblem<dim> direct_elastic_eigenproblem(const Domain<dim>& domain,
                                                   const ParticleSet<dim>& set,
                                                   const Assembled& assembly,
                                                   bool with_strain) const;

  /// Whether a resolution means what it means for the domain's mesh (cells per edge,
  /// refinements of a ball), as for mesh nodes and every particle set on a ball, rather than
  /// lattice intervals.
  bool resolution_is_the_mesh_s(const Domain<dim>& domain) const;

  ParticleSettings settings;
};
} // namespace sphfem

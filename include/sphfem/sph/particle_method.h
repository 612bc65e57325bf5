#pragma once

#include <sphfem/core/method.h>
#include <sphfem/sph/particle_operators.h>

#include <memory>
#include <string>

namespace dealii
{
class ParameterHandler;
}

namespace sphfem
{
class Kernel;
struct ParticleSet;

/// How the particles are laid out on the bar.
enum class ParticleDistribution
{
  uniform,
  perturbed,
  graded
};

struct ParticleSettings
{
  unsigned int n_particles = 101;
  ParticleDistribution distribution = ParticleDistribution::uniform;
  bool half_end_volumes = false;
  double perturbation = 0.3;
  double grading_ratio = 4.0;
  unsigned int random_seed = 1;
  std::string kernel = "cubic-spline";
  double smoothing_length_ratio = 2.0;

  /// `n` particles on [0, length] with their smoothing lengths.
  ParticleSet make_particles(double length, unsigned int n) const;
};

/// What every particle (collocation) kind shares, so far on the bar: the particle set, the
/// kernel, and the use of its D1 and D2 in the harness (formulas section 4):
/// - spectrum: A = -D2 on the free particles; a fixed end drops its particle, a free end
///   eliminates it through its D1 row (u'_b = 0). B is the identity.
/// - static problem: EA (D2 u)_i = -f(x_i) at the interior particles, u_b = g (dirichlet) or
///   (D1 u)_b = g (neumann) at the ends, solved with UMFPACK.
/// A kind derives from it, declares its own entries after declare_particle_parameters() (a
/// kind without entries of its own inherits both declaring and reading them) and builds its
/// operators in assemble().
class ParticleMethod : public Method<1>
{
public:
  static void declare_particle_parameters(dealii::ParameterHandler& prm);
  static void declare_parameters(dealii::ParameterHandler& prm)
  {
    declare_particle_parameters(prm);
  }

  void parse_parameters(dealii::ParameterHandler& prm) override;
  std::string description(const Domain<1>& domain) const override;
  unsigned int resolution(const Domain<1>&) const override { return settings.n_particles - 1; }
  DiscreteProblem<1> eigenproblem(const Domain<1>& domain, unsigned int intervals) const override;
  StaticSystem<1> static_system(const Domain<1>& domain,
                                const StaticProblem<1>& problem,
                                unsigned int intervals) const override;
  DerivativeSample<1> derivatives(const Domain<1>& domain,
                                  const dealii::Function<1, double>& f,
                                  unsigned int intervals) const override;

  /// The operators on `particles`. A singular moment matrix becomes an InputError that names
  /// the particle and the smallest smoothing length ratio with which every moment matrix of
  /// this particle distribution can be solved.
  ParticleOperators operators(const ParticleSet& particles, double length) const;

  const ParticleSettings& particle_settings() const { return settings; }

protected:
  /// The kind's own entries; `prm` is in the configuration's subsection.
  virtual void parse_operator_parameters(dealii::ParameterHandler&) {}
  /// e.g. "mfpm-corrected (third-order)".
  virtual std::string operator_description() const = 0;
  virtual ParticleOperators assemble(const ParticleSet& particles, const Kernel& kernel) const = 0;

private:
  ParticleSettings settings;
};
} // namespace sphfem

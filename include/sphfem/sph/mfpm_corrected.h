#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// The two constructions of formulas section 3 that make the seed's projection second order
/// at every particle of the bar, the boundary one included.
enum class MfpmCorrection
{
  /// (a) Psi_1 = W (1 + a_i q + b_i q^2), with a_i, b_i such that the moments m_1 and m_3 of
  /// Psi_1 vanish at particle i, and Psi_2 = W'.
  moment_corrected,
  /// (b) third-order Taylor expansion, m = 3, Psi = {W, W', q^2 W'}.
  third_order
};

/// On the bar.
ParticleOperators<1> mfpm_corrected_operators(const ParticleSet<1>& particles,
                                              const Kernel& kernel,
                                              MfpmCorrection correction);

/// (b) in d dimensions (formulas section 9): m = 3, the even functions of the d-dimensional
/// MFPM for the second derivatives and W'(|r|) q^alpha / |q|, |alpha| = 1 and 3, for the first
/// and the third; on the bar the span of {W, W', q^2 W'}. `with_hessian`: also the Hessian
/// rows.
template <int dim>
ParticleOperators<dim> third_order_mfpm_operators(const ParticleSet<dim>& particles,
                                                  const Kernel& kernel,
                                                  bool with_hessian = false);
} // namespace sphfem

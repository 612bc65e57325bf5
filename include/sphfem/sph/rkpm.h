#pragma once

#include <sphfem/sph/particle_operators.h>

namespace sphfem
{
/// Reproducing kernel particle method (Liu, Jun, Li, Adee, Belytschko 1995): the corrected
/// kernel C(x) W with C = H(0)^T M^{-1} H(r), H the monomials up to `basis_degree` and
/// M = sum_j H(r_j) H(r_j)^T W_j V_j, reproduces those polynomials. The derivatives come
/// from the corrected kernel through the derivative reproducing conditions (implicit
/// gradients): D^alpha_ij = alpha! e_alpha^T M^{-1} H(r_ij) W_ij V_j. A linear basis gives
/// the gradient, and the Laplacian is then its divergence; a quadratic basis gives both
/// directly, and with `with_hessian` every second derivative.
template <int dim>
ParticleOperators<dim> rkpm_operators(const ParticleSet<dim>& particles,
                                      const Kernel& kernel,
                                      unsigned int basis_degree,
                                      bool with_hessian = false);
} // namespace sphfem

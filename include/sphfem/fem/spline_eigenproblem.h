#pragma once

#include <sphfem/core/discrete_problem.h>
#include <sphfem/fem/spline_space.h>

#include <vector>

namespace sphfem
{
/// A x = lambda B x on the tensor product of `spaces` (one per direction, the first fastest;
/// the bar has one): A = K and B = M of spline_matrices, combined by tensor_stiffness and
/// tensor_mass, every unknown at the Greville points of its factors. By boundary part
/// (2 d and 2 d + 1, the faces x_d = 0 and L) where `loaded_parts` holds, the load of a unit
/// du/dn, int_face B_I dS: direction d's end values times the integrals of the other
/// directions' functions. With `with_strain` also du/dx_0 at the centre of every cell, as for
/// FE_Q.
template <int dim>
DiscreteProblem<dim> spline_eigenproblem(const std::vector<SplineSpace>& spaces,
                                         bool lumped,
                                         const std::vector<bool>& loaded_parts,
                                         bool with_strain);
} // namespace sphfem

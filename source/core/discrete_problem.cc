#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>

namespace sphfem
{
unsigned int MatrixPair::size() const
{
  return distributed ? distributed->owned.size() : (A.empty() ? 0 : A.m());
}

bool MatrixPair::has_identity_mass() const
{
  return distributed ? distributed->identity_mass : B.empty();
}
} // namespace sphfem

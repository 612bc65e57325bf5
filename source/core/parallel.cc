#include <sphfem/core/parallel.h>

#include <deal.II/base/mpi.h>

namespace sphfem::parallel
{
unsigned int n_ranks()
{
  return dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
}

bool is_root()
{
  return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
}
} // namespace sphfem::parallel

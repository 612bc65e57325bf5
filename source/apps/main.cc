#include <sphfem/core/parallel.h>
#include <sphfem/driver/application.h>

#include <deal.II/base/mpi.h>

#include <iostream>
#include <optional>

int main(int argc, char** argv)
{
  // MPI is initialised only when an MPI launcher started the process: a serial run does not
  // pay for it.
  std::optional<dealii::Utilities::MPI::MPI_InitFinalize> mpi;
  if (sphfem::parallel::launched_by_mpi())
    mpi.emplace(argc, argv);
  return sphfem::run_application(argc, argv, std::cout, std::cerr);
}

#include <sphfem/driver/application.h>

#include <deal.II/base/mpi.h>

#include <iostream>

int main(int argc, char** argv)
{
  // deal.II's Trilinos and PETSc interfaces need MPI initialised, even for a serial run.
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  return sphfem::run_application(argc, argv, std::cout, std::cerr);
}

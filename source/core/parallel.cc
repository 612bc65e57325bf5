#include <sphfem/core/parallel.h>

#include <deal.II/base/mpi.h>

#include <atomic>

namespace sphfem::parallel
{
namespace
{
/// How many RankAlone scopes live.
std::atomic<unsigned int> alone{0};
} // namespace

RankAlone::RankAlone()
{
  ++alone;
}

RankAlone::~RankAlone()
{
  --alone;
}

unsigned int n_ranks()
{
  if (alone > 0)
    return 1;
  return dealii::Utilities::MPI::job_supports_mpi()
             ? dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
             : 1;
}

bool is_root()
{
  return !dealii::Utilities::MPI::job_supports_mpi() ||
         dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
}
} // namespace sphfem::parallel

#include <cstdlib>

namespace sphfem::parallel
{
bool launched_by_mpi()
{
  // What Open MPI, MPICH and Intel MPI (hydra), and PMIx-based launchers set in every rank.
  for (const char* variable :
       {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(variable) != nullptr)
      return true;
  return false;
}
} // namespace sphfem::parallel

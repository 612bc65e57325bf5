#pragma once

namespace sphfem
{
/// Under `mpirun -np P`, every rank reads the parameter file; in 2D and 3D the finite element
/// meshes are distributed over the ranks (p4est) and assembled where their cells are owned, and
/// so are particles (with the cells of a background mesh, ParticlePartition); 1D problems are
/// built whole on every rank; the sparse solvers distribute their rows over
/// the ranks, and only rank 0 prints and writes. A process not started by an MPI launcher
/// does not initialise MPI at all.
namespace parallel
{
/// Whether an MPI launcher (mpirun, mpiexec, srun with PMI) started this process: only then
/// is MPI initialised.
bool launched_by_mpi();

/// The number of MPI ranks of MPI_COMM_WORLD (1 without MPI).
unsigned int n_ranks();

/// Whether this is rank 0, which prints and writes.
bool is_root();

/// While one lives, this rank computes alone: n_ranks() is 1, so that every problem is built
/// whole and solved serially here (configurations shared between the ranks, each whole on
/// one). is_root() is unchanged: only rank 0 prints and writes.
class RankAlone
{
public:
  RankAlone();
  ~RankAlone();
  RankAlone(const RankAlone&) = delete;
  RankAlone& operator=(const RankAlone&) = delete;
};
} // namespace parallel
} // namespace sphfem

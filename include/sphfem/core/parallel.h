#pragma once

namespace sphfem
{
/// Under `mpirun -np P`, every rank reads the parameter file and builds the same discrete
/// problems; the sparse solvers then distribute their rows over the ranks, and only rank 0
/// prints and writes.
namespace parallel
{
/// The number of MPI ranks of MPI_COMM_WORLD (1 for a serial run).
unsigned int n_ranks();

/// Whether this is rank 0, which prints and writes.
bool is_root();
} // namespace parallel
} // namespace sphfem

#include <sphfem/core/discrete_problem.h>
#include <sphfem/core/distributed_matrix_pair.h>
#include <sphfem/core/sparse_row_builder.h>
#include <sphfem/solvers/distributed_matrix.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

namespace sphfem
{
std::vector<MatrixEntry> all_gathered(const std::vector<MatrixEntry>& entries)
{
  std::vector<MatrixEntry> all;
  for (const auto& block : dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, entries))
    all.insert(all.end(), block.begin(), block.end());
  return all;
}

dealii::IndexSet owned_rows(const unsigned int n)
{
  const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  dealii::IndexSet owned(n);
  owned.add_range(static_cast<std::size_t>(n) * rank / ranks,
                  static_cast<std::size_t>(n) * (rank + 1) / ranks);
  owned.compress();
  return owned;
}

void distribute(const dealii::SparseMatrix<double>& serial,
                const dealii::IndexSet& owned,
                dealii::TrilinosWrappers::SparseMatrix& result)
{
  dealii::DynamicSparsityPattern pattern(serial.m(), serial.n());
  for (const auto i : owned)
    for (auto entry = serial.begin(i); entry != serial.end(i); ++entry)
      pattern.add(i, entry->column());
  result.reinit(owned, owned, pattern, MPI_COMM_WORLD);
  for (const auto i : owned)
    for (auto entry = serial.begin(i); entry != serial.end(i); ++entry)
      result.set(i, entry->column(), entry->value());
  result.compress(dealii::VectorOperation::insert);
}

dealii::TrilinosWrappers::MPI::Vector distribute(const dealii::Vector<double>& serial,
                                                 const dealii::IndexSet& owned)
{
  dealii::TrilinosWrappers::MPI::Vector result(owned, MPI_COMM_WORLD);
  for (const auto i : owned)
    result[i] = serial[i];
  result.compress(dealii::VectorOperation::insert);
  return result;
}

dealii::Vector<double> gather(const dealii::TrilinosWrappers::MPI::Vector& distributed)
{
  std::vector<double> local;
  for (const auto i : distributed.locally_owned_elements())
    local.push_back(distributed[i]);
  // Blocks come back in rank order, which is the order of the rows.
  const auto blocks = dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, local);
  dealii::Vector<double> whole(distributed.size());
  std::size_t next = 0;
  for (const auto& block : blocks)
    for (const double value : block)
      whole[next++] = value;
  return whole;
}
} // namespace sphfem

namespace sphfem
{
namespace
{
/// Every row of a distributed matrix, whole on every rank.
void gather_rows(const dealii::TrilinosWrappers::SparseMatrix& distributed,
                 const dealii::IndexSet& owned,
                 dealii::SparsityPattern& pattern,
                 dealii::SparseMatrix<double>& whole)
{
  std::vector<MatrixEntry> entries;
  for (const auto row : owned)
    for (auto entry = distributed.begin(row); entry != distributed.end(row); ++entry)
      entries.push_back({static_cast<unsigned int>(row), static_cast<unsigned int>(entry->column()),
                         entry->value()});
  const unsigned int n = owned.size();
  SparseRowBuilder builder(n, n);
  for (const auto& entry : all_gathered(entries))
    builder.add(entry.row, entry.column, entry.value);
  builder.build(pattern, whole);
}
} // namespace

MatrixPair gathered(const MatrixPair& pair)
{
  if (!pair.distributed)
    return pair;
  MatrixPair whole;
  whole.symmetric = pair.symmetric;
  whole.eigenvalue_bound = pair.eigenvalue_bound;
  whole.patterns = {std::make_shared<dealii::SparsityPattern>(),
                    std::make_shared<dealii::SparsityPattern>()};
  gather_rows(pair.distributed->A, pair.distributed->owned, *whole.patterns[0], whole.A);
  if (!pair.distributed->identity_mass)
    gather_rows(pair.distributed->B, pair.distributed->owned, *whole.patterns[1], whole.B);
  return whole;
}
} // namespace sphfem

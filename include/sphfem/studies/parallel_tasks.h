#pragma once

#include <sphfem/core/run_log.h>

#include <functional>
#include <string>
#include <vector>

namespace sphfem
{
template <int dim>
struct RunDescription;

/// How a study's independent computations share the cores.
struct ParallelPlan
{
  unsigned int threads = 1;
  /// Under MPI: whole configurations on the ranks in turn (run_tasks_across_ranks) instead of
  /// each configuration's rows shared between them.
  bool across_ranks = false;
  /// For the log: on how many threads, or why one after another.
  std::string description;
};

/// The plan for one computation per configuration of the run, when the run's `Parallel
/// configurations` asks for it (auto: when a configuration is swept), there are several
/// configurations and each is small (an estimate from its resolution, or from `resolution`
/// where it is not 0, of at most `largest_shared_problem` unknowns): on one MPI rank as many
/// threads as deal.II allows (MultithreadInfo::n_threads(): the cores, or
/// DEAL_II_NUM_THREADS), under MPI whole configurations on the ranks in turn; else one after
/// another, each with the cores to itself (and under MPI its rows shared between the ranks).
template <int dim>
ParallelPlan plan_for_configurations(const RunDescription<dim>& run, unsigned int resolution = 0);

/// Runs task(i) for every i < n on plan.threads threads, the BLAS single-threaded meanwhile
/// (each task its own thread instead of all queuing for the BLAS's); done(i) is called one at
/// a time, in increasing i, as soon as task(i) and every task before it have finished. The
/// first exception of a task (or of its done) in order of i is rethrown once every thread has
/// stopped; no task starts after it. With one thread: task(0), done(0), task(1), ... in the calling
/// thread.
void run_tasks(unsigned int n,
               const ParallelPlan& plan,
               const std::function<void(unsigned int)>& task,
               const std::function<void(unsigned int)>& done);

/// Under MPI, on every rank: task(i) for every i < n on rank i mod P, the rank alone
/// (parallel::RankAlone: its problems built whole) and the BLAS on one thread; after each round
/// of P tasks every rank receives their results and calls done(i, result, whether i was
/// computed here) in increasing i. A task's exception is rethrown on every rank once the
/// round's earlier tasks are done, an InputError as an InputError; no round starts after it.
void run_tasks_across_ranks(
    unsigned int n,
    const std::function<std::string(unsigned int)>& task,
    const std::function<void(unsigned int, const std::string&, bool)>& done);

/// `plan` for a study whose results are not sent between ranks: whole configurations on the
/// ranks become one after another, their rows shared between the ranks.
ParallelPlan on_threads_only(ParallelPlan plan);

/// The plan of such a study: on_threads_only(plan_for_configurations(run, resolution)), said
/// in `log` under the study's name `study` where there are several configurations, and the
/// log's count of the study's `steps` begun.
template <int dim>
ParallelPlan announced_plan(const RunDescription<dim>& run,
                            RunLog& log,
                            const std::string& study,
                            unsigned int steps,
                            unsigned int resolution = 0);

/// The record of every configuration c < n, record_of(c, lines), computed on `plan` (see
/// run_tasks): returned in the order of the configurations, the progress lines each collects
/// in `lines` written to `log` as steps in that order too.
template <typename Record>
std::vector<Record> records_of_configurations(
    const unsigned int n,
    const ParallelPlan& plan,
    RunLog& log,
    const std::function<Record(unsigned int, std::vector<std::string>&)>& record_of)
{
  std::vector<Record> records(n);
  std::vector<std::vector<std::string>> lines(n);
  run_tasks(
      n, plan, [&](const unsigned int c) { records[c] = record_of(c, lines[c]); },
      [&](const unsigned int c) {
        for (const std::string& line : lines[c])
          log.step_done(line);
      });
  return records;
}

/// The largest problem, in unknowns, that plan_for_configurations shares the cores with others.
constexpr unsigned int largest_shared_problem = 20000;
} // namespace sphfem

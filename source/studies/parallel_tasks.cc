#include <sphfem/core/domain.h>
#include <sphfem/core/equation.h>
#include <sphfem/core/input_error.h>
#include <sphfem/core/parallel.h>
#include <sphfem/core/run_description.h>
#include <sphfem/solvers/blas_threads.h>
#include <sphfem/studies/parallel_tasks.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace sphfem
{
namespace
{
/// About how many unknowns the configuration has at `resolution` (0: its own): nodes along an
/// edge to the power dim, times the components (a ball's resolution is its refinements,
/// 4 x 2^level cells across).
template <int dim>
double estimated_unknowns(const Domain<dim>& domain,
                          const Method<dim>& method,
                          const unsigned int resolution)
{
  const unsigned int n = resolution > 0 ? resolution : method.resolution(domain);
  const double across = domain.resolution_is_refinement_level()
                            ? 4.0 * std::pow(2.0, n)
                            : double(n) * std::max(1u, method.polynomial_degree());
  return std::pow(across + 1.0, dim) * domain.equation->n_components();
}
} // namespace

template <int dim>
ParallelPlan plan_for_configurations(const RunDescription<dim>& run, const unsigned int resolution)
{
  const unsigned int cores = dealii::MultithreadInfo::n_threads();
  const unsigned int ranks = parallel::n_ranks();
  ParallelPlan plan;
  if (run.methods.size() < 2 || (cores < 2 && ranks < 2))
  {
    plan.description = "one after another, on one thread";
    return plan;
  }
  const std::string shared_rows =
      ranks > 1 ? ", the rows of each shared between the ranks" : std::string();
  const bool swept =
      std::any_of(run.methods.begin(), run.methods.end(),
                  [](const auto& configuration) { return !configuration.swept.empty(); });
  if (run.parallel_configurations == ParallelConfigurations::never ||
      (run.parallel_configurations == ParallelConfigurations::automatic && !swept))
  {
    plan.description = "one after another" + shared_rows + " ('Parallel configurations = " +
                       parallel_configurations_names().name(run.parallel_configurations) +
                       (swept ? "'" : "' and no configuration is swept") + ")";
    return plan;
  }
  for (const auto& configuration : run.methods)
  {
    const double unknowns = estimated_unknowns(run.domain, *configuration.method, resolution);
    if (unknowns > largest_shared_problem)
    {
      plan.description = "one after another" + shared_rows + ": " + configuration.label +
                         " has about " + std::to_string(static_cast<long>(unknowns)) +
                         " unknowns and the " + (ranks > 1 ? "ranks" : "cores") + " to itself";
      return plan;
    }
  }
  if (ranks > 1)
  {
    plan.across_ranks = true;
    plan.description = "whole configurations on the " + std::to_string(ranks) +
                       " ranks in turn, each built and solved on one";
    return plan;
  }
  plan.threads = std::min<unsigned int>(cores, run.methods.size());
  plan.description = std::to_string(plan.threads) + " configurations at a time, one per thread";
  return plan;
}

ParallelPlan on_threads_only(ParallelPlan plan)
{
  if (plan.across_ranks)
    plan = {1, false, "one after another, the rows of each shared between the ranks"};
  return plan;
}

template <int dim>
ParallelPlan announced_plan(const RunDescription<dim>& run,
                            RunLog& log,
                            const std::string& study,
                            const unsigned int steps,
                            const unsigned int resolution)
{
  const ParallelPlan plan = on_threads_only(plan_for_configurations(run, resolution));
  if (run.methods.size() > 1)
    log.message(study + ": " + plan.description);
  log.begin(study, steps);
  return plan;
}

void run_tasks_across_ranks(const unsigned int n,
                            const std::function<std::string(unsigned int)>& task,
                            const std::function<void(unsigned int, const std::string&, bool)>& done)
{
  const unsigned int ranks = parallel::n_ranks();
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  // A rank's message: 'r' and the task's result, 'i' and an InputError's text, 'e' and
  // another exception's, or nothing (no task this round).
  for (unsigned int first = 0; first < n; first += ranks)
  {
    std::string message;
    if (first + rank < n)
      try
      {
        const parallel::RankAlone alone;
        const BlasThreads one_blas_thread(1);
        message = "r" + task(first + rank);
      }
      catch (const InputError& error)
      {
        message = std::string("i") + error.what();
      }
      catch (const std::exception& error)
      {
        message = std::string("e") + error.what();
      }
    const std::vector<std::string> round =
        dealii::Utilities::MPI::all_gather(MPI_COMM_WORLD, message);
    for (unsigned int r = 0; r < ranks && first + r < n; ++r)
    {
      const std::string& received = round[r];
      if (received.front() == 'i')
        throw InputError(received.substr(1));
      if (received.front() == 'e')
        throw std::runtime_error(received.substr(1));
      done(first + r, received.substr(1), r == rank);
    }
  }
}

void run_tasks(const unsigned int n,
               const ParallelPlan& plan,
               const std::function<void(unsigned int)>& task,
               const std::function<void(unsigned int)>& done)
{
  if (plan.threads <= 1 || n < 2)
  {
    for (unsigned int i = 0; i < n; ++i)
    {
      task(i);
      done(i);
    }
    return;
  }
  const BlasThreads one_blas_thread_each(1);
  std::vector<std::exception_ptr> errors(n);
  std::vector<bool> finished(n, false);
  std::atomic<unsigned int> next_task{0};
  std::atomic<bool> stop{false};
  std::mutex reporting;
  unsigned int next_done = 0;
  const auto worker = [&] {
    for (unsigned int i = next_task++; i < n && !stop; i = next_task++)
    {
      try
      {
        task(i);
      }
      catch (...)
      {
        errors[i] = std::current_exception();
        stop = true;
      }
      const std::lock_guard<std::mutex> lock(reporting);
      finished[i] = true;
      while (next_done < n && finished[next_done] && !errors[next_done])
        try
        {
          done(next_done);
          ++next_done;
        }
        catch (...)
        {
          errors[next_done] = std::current_exception();
          stop = true;
        }
    }
  };
  std::vector<std::thread> threads;
  for (unsigned int t = 0; t < std::min(plan.threads, n); ++t)
    threads.emplace_back(worker);
  for (auto& thread : threads)
    thread.join();
  for (const auto& error : errors)
    if (error)
      std::rethrow_exception(error);
}

template ParallelPlan plan_for_configurations(const RunDescription<1>&, unsigned int);
template ParallelPlan
announced_plan(const RunDescription<1>&, RunLog&, const std::string&, unsigned int, unsigned int);
template ParallelPlan plan_for_configurations(const RunDescription<2>&, unsigned int);
template ParallelPlan
announced_plan(const RunDescription<2>&, RunLog&, const std::string&, unsigned int, unsigned int);
template ParallelPlan plan_for_configurations(const RunDescription<3>&, unsigned int);
template ParallelPlan
announced_plan(const RunDescription<3>&, RunLog&, const std::string&, unsigned int, unsigned int);
} // namespace sphfem

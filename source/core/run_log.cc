#include <sphfem/core/run_log.h>

#include <ostream>

namespace sphfem
{
RunLog::RunLog(std::ostream& out, const bool quiet)
    : out(out)
    , quiet(quiet)
    , timer(out, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
{
}

void RunLog::message(const std::string& line)
{
  if (!quiet)
    out << line << std::endl;
}

dealii::TimerOutput::Scope RunLog::stage(const std::string& name)
{
  return dealii::TimerOutput::Scope(timer, name);
}

std::map<std::string, double> RunLog::wall_times() const
{
  return timer.get_summary_data(dealii::TimerOutput::total_wall_time);
}
} // namespace sphfem

#include <sphfem/core/run_log.h>

#include <iomanip>
#include <ostream>
#include <sstream>

namespace sphfem
{
RunLog::RunLog(std::ostream& out, std::ostream& err, const bool quiet)
  : out(out)
  , err(err)
  , quiet(quiet)
  , timer(out, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
{
}

void RunLog::message(const std::string& line)
{
  if (!quiet)
    out << line << std::endl;
}

void RunLog::warning(const std::string& line)
{
  err << "sphfem: warning: " << line << std::endl;
}

void RunLog::begin(const std::string& name, const unsigned int total)
{
  study = name;
  total_steps = total;
  steps_done = 0;
  study_timer.restart();
}

void RunLog::step_done(const std::string& line)
{
  ++steps_done;
  const double elapsed = study_timer.wall_time();
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << "[" << study << " " << steps_done << "/"
       << total_steps << ", " << elapsed << " s";
  if (steps_done < total_steps)
    text << ", about " << elapsed / steps_done * (total_steps - steps_done) << " s left";
  text << "] " << line;
  message(text.str());
}

dealii::TimerOutput::Scope RunLog::stage(const std::string& name)
{
  return dealii::TimerOutput::Scope(timer, name);
}

void RunLog::add_time(const std::string& name, const double seconds)
{
  times_added[name] += seconds;
}

std::map<std::string, double> RunLog::wall_times() const
{
  std::map<std::string, double> times =
      timer.get_summary_data(dealii::TimerOutput::total_wall_time);
  for (const auto& [name, seconds] : times_added)
    times[name] += seconds;
  return times;
}
} // namespace sphfem

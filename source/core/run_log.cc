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

void RunLog::write(std::ostream& stream, const std::string& line)
{
  stream << line << std::endl;
}

void RunLog::message(const std::string& line)
{
  const std::lock_guard<std::mutex> lock(lines);
  if (!quiet)
    write(out, line);
}

void RunLog::warning(const std::string& line)
{
  const std::lock_guard<std::mutex> lock(lines);
  write(err, "sphfem: warning: " + line);
}

void RunLog::begin(const std::string& name, const unsigned int total)
{
  const std::lock_guard<std::mutex> lock(lines);
  study = name;
  total_steps = total;
  steps_done = 0;
  study_timer.restart();
}

void RunLog::step_done(const std::string& line)
{
  const std::lock_guard<std::mutex> lock(lines);
  ++steps_done;
  const double elapsed = study_timer.wall_time();
  std::ostringstream text;
  text << std::fixed << std::setprecision(1) << "[" << study << " " << steps_done << "/"
       << total_steps << ", " << elapsed << " s";
  if (steps_done < total_steps)
    text << ", about " << elapsed / steps_done * (total_steps - steps_done) << " s left";
  text << "] " << line;
  if (!quiet)
    write(out, text.str());
}

dealii::TimerOutput::Scope RunLog::stage(const std::string& name)
{
  return dealii::TimerOutput::Scope(timer, name);
}

void RunLog::add_time(const std::string& name, const double seconds)
{
  const std::lock_guard<std::mutex> lock(lines);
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

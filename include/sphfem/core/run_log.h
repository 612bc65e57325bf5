#pragma once

#include <deal.II/base/timer.h>

#include <iosfwd>
#include <map>
#include <mutex>
#include <string>

namespace sphfem
{
/// Progress on the terminal and the wall time of every stage of a run (for run.json). Safe to
/// use from several threads at once (configurations computed side by side): lines are written
/// whole, and the stages of simultaneous computations each count their own wall time.
class RunLog
{
public:
  RunLog(std::ostream& out, std::ostream& err, bool quiet);

  /// One line on the error stream, even when quiet.
  void warning(const std::string& line);

  /// One line of progress; nothing when quiet.
  void message(const std::string& line);

  /// Starts counting the `total` steps of a study, for the estimate of the time left.
  void begin(const std::string& study, unsigned int total);

  /// One step of the study begun last is done: prints `line` with the step count, the
  /// elapsed time and an estimate of the time left.
  void step_done(const std::string& line);

  /// Times a stage for as long as the returned object lives; stages with the same name add up.
  dealii::TimerOutput::Scope stage(const std::string& name);

  /// Adds `seconds` to a stage timed elsewhere (a part of a stage, measured by the code that
  /// knows the part).
  void add_time(const std::string& name, double seconds);

  /// Seconds of wall time per stage.
  std::map<std::string, double> wall_times() const;

private:
  /// Writes `line` to `stream`; `lines` is locked.
  void write(std::ostream& stream, const std::string& line);

  std::mutex lines;
  std::ostream& out;
  std::ostream& err;
  bool quiet;
  dealii::TimerOutput timer;
  std::string study;
  unsigned int total_steps = 0;
  unsigned int steps_done = 0;
  dealii::Timer study_timer;
  std::map<std::string, double> times_added;
};
} // namespace sphfem

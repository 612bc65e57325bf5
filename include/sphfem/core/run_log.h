#pragma once

#include <deal.II/base/timer.h>

#include <iosfwd>
#include <map>
#include <string>

namespace sphfem
{
/// Progress on the terminal and the wall time of every stage of a run (for run.json).
class RunLog
{
public:
  RunLog(std::ostream& out, bool quiet);

  /// One line of progress; nothing when quiet.
  void message(const std::string& line);

  /// Times a stage for as long as the returned object lives; stages with the same name add up.
  dealii::TimerOutput::Scope stage(const std::string& name);

  /// Seconds of wall time per stage.
  std::map<std::string, double> wall_times() const;

private:
  std::ostream& out;
  bool quiet;
  dealii::TimerOutput timer;
};
} // namespace sphfem

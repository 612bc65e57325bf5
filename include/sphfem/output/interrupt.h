#pragma once

#include <string>

namespace sphfem
{
/// SIGINT handling that leaves no partial result behind: while a run computes, nothing is on
/// disk and an interrupt ends the process at once (exit code 130). While its results are
/// staged, the interrupt is only recorded, so that the staging can be removed.
namespace interrupt
{
void install_handler();

/// The line an interrupt during a computation prints before the process ends (a batch names
/// the files already complete); "sphfem: interrupted; nothing written" unless set.
void set_message(const std::string& line);
/// The line set_message() set last.
std::string current_message();

/// Staging starts: an interrupt is recorded rather than acted on.
void begin_staging();
/// Staging ends; returns whether an interrupt arrived meanwhile.
bool end_staging();

/// Records an interrupt seen otherwise (a child process killed by SIGINT).
void record();

/// Blocks SIGINT while it lives (for the renames that publish the results).
class Deferred
{
public:
  Deferred();
  ~Deferred();
};
} // namespace interrupt

/// Thrown when a run was interrupted; main exits with code 130.
struct Interrupted
{
};
} // namespace sphfem

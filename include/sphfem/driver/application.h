#pragma once

#include <iosfwd>

namespace sphfem
{
/// The sphfem command line: runs a parameter file, prints the parameters or the help.
/// Returns the exit code: 0 on success, 2 for bad input (one line on `err`, no output
/// written), 1 if the computation itself fails.
int run_application(int argc, char** argv, std::ostream& out, std::ostream& err);
} // namespace sphfem

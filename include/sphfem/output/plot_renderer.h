#pragma once

#include <string>
#include <vector>

namespace sphfem
{
/// Whether a gnuplot program is on the PATH.
bool gnuplot_available();

/// Renders every script in `directory` with gnuplot, as many at a time as the machine has
/// cores, each in a gnuplot process kept from one call to the next; what went wrong with each
/// (gnuplot's first error line), or an empty string, in their order. Sets the interrupt flag
/// if gnuplot died of SIGINT.
std::vector<std::string> render_plots(const std::string& directory,
                                      const std::vector<std::string>& scripts);
} // namespace sphfem

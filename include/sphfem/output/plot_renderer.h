#pragma once

#include <string>
#include <vector>

namespace sphfem
{
/// Whether a gnuplot program is on the PATH.
bool gnuplot_available();

/// Runs `gnuplot <script>` in `directory`. Returns an empty string on success, or what went
/// wrong (gnuplot's first error line). Sets the interrupt flag if gnuplot died of SIGINT.
std::string render_plot(const std::string& directory, const std::string& script);

/// render_plot() for every script, two at a time (the machine's cores); what went wrong with
/// each, in their order.
std::vector<std::string> render_plots(const std::string& directory,
                                      const std::vector<std::string>& scripts);
} // namespace sphfem

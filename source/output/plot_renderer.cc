#include <sphfem/output/interrupt.h>
#include <sphfem/output/plot_renderer.h>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

namespace sphfem
{
bool gnuplot_available()
{
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
}

std::string render_plot(const std::string& directory, const std::string& script)
{
  const std::string log = script + ".log";
  const std::string command =
      "cd '" + directory + "' && gnuplot '" + script + "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(directory + "/" + log);
  std::string first_line;
  std::getline(in, first_line);
  std::remove((directory + "/" + log).c_str());
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT)
    interrupt::record();
  if (status == 0)
    return "";
  return first_line.empty() ? "gnuplot exited with status " + std::to_string(status) : first_line;
}
} // namespace sphfem

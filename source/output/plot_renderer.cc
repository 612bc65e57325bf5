#include <sphfem/output/interrupt.h>
#include <sphfem/output/plot_renderer.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <thread>

namespace sphfem
{
bool gnuplot_available()
{
  // Looked up in PATH here rather than by a shell, which costs a process.
  const char* path = std::getenv("PATH");
  std::string directories = path ? path : "";
  for (std::size_t begin = 0; begin <= directories.size();)
  {
    const std::size_t end = std::min(directories.find(':', begin), directories.size());
    const std::string candidate =
        (end > begin ? directories.substr(begin, end - begin) : std::string(".")) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0)
      return true;
    begin = end + 1;
  }
  return false;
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

std::vector<std::string> render_plots(const std::string& directory,
                                      const std::vector<std::string>& scripts)
{
  std::vector<std::string> problems(scripts.size());
  std::atomic<std::size_t> next(0);
  const auto render = [&] {
    for (std::size_t k = next++; k < scripts.size(); k = next++)
      problems[k] = render_plot(directory, scripts[k]);
  };
  const unsigned int workers =
      std::min<std::size_t>(scripts.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (unsigned int w = 1; w < workers; ++w)
    threads.emplace_back(render);
  render();
  for (auto& thread : threads)
    thread.join();
  return problems;
}
} // namespace sphfem

#include <sphfem/output/interrupt.h>
#include <sphfem/output/plot_renderer.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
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

namespace
{
/// A gnuplot process kept while sphfem runs, fed scripts on its standard input: starting
/// gnuplot and its cairo terminal costs twice what a small plot takes to draw, and a batch of
/// files draws many. Its standard error is its standard output, on which each script ends
/// with a line that says whether it drew or what its first error was.
class GnuplotSession
{
public:
  GnuplotSession() = default;
  GnuplotSession(const GnuplotSession&) = delete;
  GnuplotSession& operator=(const GnuplotSession&) = delete;
  ~GnuplotSession() { stop(); }

  std::string render(const std::string& directory, const std::string& script)
  {
    if (pid <= 0 && !start())
      return "gnuplot could not be started";
    // Each script starts from gnuplot's defaults, and its last output file is closed
    // before the marker, so that the files are complete when it is seen.
    // The directory absolute: the session's working directory is the last script's. An error
    // ends the script, not gnuplot, which then reports it in GPVAL_ERRMSG.
    const std::string commands = "reset session\nreset errors\ncd '" +
                                 std::filesystem::absolute(directory).string() + "'\nload '" +
                                 script + "'\nunset output\nprint (GPVAL_ERRNO == 0 ? '" +
                                 rendered + "' : '" + failed + "'.GPVAL_ERRMSG)\n";
    std::string printed;
    if (write_all(commands))
      while (true)
      {
        const std::size_t done = printed.find(rendered + "\n");
        if (done != std::string::npos)
          return "";
        const std::size_t error = printed.find(failed);
        if (error != std::string::npos && printed.find('\n', error) != std::string::npos)
        {
          const std::size_t begin = error + failed.size();
          return printed.substr(begin, printed.find('\n', begin) - begin);
        }
        char buffer[4096];
        const ssize_t n = ::read(from_gnuplot, buffer, sizeof(buffer));
        if (n <= 0)
          break;
        printed.append(buffer, n);
      }
    // gnuplot left: killed, say.
    const int status = stop();
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGINT)
      interrupt::record();
    return "gnuplot exited with status " + std::to_string(status);
  }

private:
  bool start()
  {
    // Close-on-exec, so that no other gnuplot of the pool inherits them and keeps this one's
    // input open; the copies on 0, 1 and 2 stay open.
    int input[2], output[2];
    if (::pipe2(input, O_CLOEXEC) != 0)
      return false;
    if (::pipe2(output, O_CLOEXEC) != 0)
    {
      ::close(input[0]);
      ::close(input[1]);
      return false;
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, input[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&actions, output[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, output[1], STDERR_FILENO);
    char program[] = "gnuplot";
    char* const arguments[] = {program, nullptr};
    const int spawned = posix_spawnp(&pid, program, &actions, nullptr, arguments, environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(input[0]);
    ::close(output[1]);
    to_gnuplot = input[1];
    from_gnuplot = output[0];
    if (spawned != 0)
    {
      pid = -1;
      stop();
      return false;
    }
    return true;
  }

  bool write_all(const std::string& text)
  {
    for (std::size_t done = 0; done < text.size();)
    {
      const ssize_t n = ::write(to_gnuplot, text.data() + done, text.size() - done);
      if (n <= 0)
        return false;
      done += n;
    }
    return true;
  }

  /// Closes the pipes and waits for gnuplot; its exit status.
  int stop()
  {
    for (int* fd : {&to_gnuplot, &from_gnuplot})
      if (*fd >= 0)
      {
        ::close(*fd);
        *fd = -1;
      }
    int status = 0;
    if (pid > 0)
      ::waitpid(pid, &status, 0);
    pid = -1;
    return status;
  }

  const std::string rendered = "sphfem: rendered", failed = "sphfem: failed: ";
  pid_t pid = -1;
  int to_gnuplot = -1, from_gnuplot = -1;
};
} // namespace

std::vector<std::string> render_plots(const std::string& directory,
                                      const std::vector<std::string>& scripts)
{
  // One session per core, kept from one call to the next.
  static std::vector<std::unique_ptr<GnuplotSession>> sessions(
      std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> problems(scripts.size());
  std::atomic<std::size_t> next(0);
  const auto render = [&](GnuplotSession& session) {
    for (std::size_t k = next++; k < scripts.size(); k = next++)
      problems[k] = session.render(directory, scripts[k]);
  };
  const unsigned int workers = std::min<std::size_t>(scripts.size(), sessions.size());
  for (unsigned int w = 0; w < workers; ++w)
    if (!sessions[w])
      sessions[w] = std::make_unique<GnuplotSession>();
  std::vector<std::thread> threads;
  for (unsigned int w = 1; w < workers; ++w)
    threads.emplace_back(render, std::ref(*sessions[w]));
  if (workers > 0)
    render(*sessions[0]);
  for (auto& thread : threads)
    thread.join();
  return problems;
}
} // namespace sphfem

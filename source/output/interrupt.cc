#include <sphfem/output/interrupt.h>

#include <unistd.h>

#include <csignal>
#include <cstring>

namespace sphfem::interrupt
{
namespace
{
volatile std::sig_atomic_t staging = 0;
volatile std::sig_atomic_t interrupted = 0;
// Formatted before the computation it is for: the handler may only write it.
char message[1024] = "\nsphfem: interrupted; nothing written\n";
std::size_t message_length = std::strlen(message);

extern "C" void on_interrupt(int)
{
  if (!staging)
  {
    // Nothing of this run is on disk yet: leave at once (write and _exit are
    // async-signal-safe).
    [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, message_length);
    ::_exit(130);
  }
  interrupted = 1;
}

sigset_t only_sigint()
{
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  return set;
}
} // namespace

void set_message(const std::string& line)
{
  const std::string text = "\n" + line.substr(0, sizeof(message) - 3) + "\n";
  sigset_t blocked = only_sigint(), previous;
  sigprocmask(SIG_BLOCK, &blocked, &previous);
  std::memcpy(message, text.c_str(), text.size() + 1);
  message_length = text.size();
  sigprocmask(SIG_SETMASK, &previous, nullptr);
}

std::string current_message()
{
  // Without the newlines around it.
  return std::string(message + 1, message_length - 2);
}

void install_handler()
{
  struct sigaction action = {};
  action.sa_handler = on_interrupt;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

void begin_staging()
{
  interrupted = 0;
  staging = 1;
}

bool end_staging()
{
  staging = 0;
  return interrupted != 0;
}

void record()
{
  interrupted = 1;
}

Deferred::Deferred()
{
  const sigset_t set = only_sigint();
  sigprocmask(SIG_BLOCK, &set, nullptr);
}

Deferred::~Deferred()
{
  const sigset_t set = only_sigint();
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
}
} // namespace sphfem::interrupt

#include <sphfem/output/interrupt.h>

#include <unistd.h>

#include <csignal>

namespace sphfem::interrupt
{
namespace
{
volatile std::sig_atomic_t staging = 0;
volatile std::sig_atomic_t interrupted = 0;

extern "C" void on_interrupt(int)
{
  if (!staging)
  {
    // Nothing is on disk yet: leave at once (write and _exit are async-signal-safe).
    const char message[] = "\nsphfem: interrupted; nothing written\n";
    [[maybe_unused]] const auto written = ::write(STDERR_FILENO, message, sizeof(message) - 1);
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

#include "cli/signals.h"

#include <signal.h>
#include <unistd.h>

namespace rm::cli {
namespace {

std::atomic<bool> gInterrupted{false};
volatile sig_atomic_t gSignal = 0;

extern "C" void onSignal(int sig) {
  if (gSignal != 0) {  // the second one: stop now
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  gSignal = sig;
  gInterrupted.store(true);
}

extern "C" void onEarlySignal(int sig) {
  static const char kMessage[] =
      "raymarch: interrupted before rendering began; nothing was written\n";
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// `handler` for SIGINT and SIGTERM.
void handleInterrupts(void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace

void installEarlySignalHandlers() { handleInterrupts(onEarlySignal); }

void installSignalHandlers() { handleInterrupts(onSignal); }

const std::atomic<bool>& interruptFlag() { return gInterrupted; }
int interruptSignal() { return gSignal; }

}  // namespace rm::cli

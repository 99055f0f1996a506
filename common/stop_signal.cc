#include "common/stop_signal.h"

#include <unistd.h>

namespace brhpo {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void OnStopSignal(int sig) {
  // First signal: stop at the next safe point. Second: leave at once.
  if (g_stop.exchange(true)) _exit(128 + sig);
}

}  // namespace

StopOnSignals::StopOnSignals() {
  g_stop.store(false);
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // as signal(2) installs handlers: system calls go on
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>* StopOnSignals::flag() const { return &g_stop; }

}  // namespace brhpo

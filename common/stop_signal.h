// SIGINT (Ctrl-C) and SIGTERM (a scheduler's notice) as a request to stop, for as long as a
// StopOnSignals lives: the first of them sets the flag that long work polls (the trainer
// finishes its episode, writes a checkpoint and returns); a second one ends the process at once
// with exit status 128 + the signal. Destruction puts the previous handlers back. One at a
// time per process (the flag is the process's).
#pragma once

#include <atomic>
#include <csignal>

namespace brhpo {

class StopOnSignals {
 public:
  StopOnSignals();  // the flag starts false
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

  // True once SIGINT or SIGTERM arrived.
  const std::atomic<bool>* flag() const;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace brhpo

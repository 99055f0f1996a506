// Seconds on the steady clock, from an arbitrary fixed origin: for durations (progress lines,
// benchmarks, the trainer's step profile), never for dates.
#pragma once

#include <chrono>

namespace brhpo {

inline double SteadySeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace brhpo

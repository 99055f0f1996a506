// The project's random number generator: std::mt19937_64 with our own draws on top.
//
// std::uniform_real_distribution and std::normal_distribution differ between standard
// libraries, so every draw that must be reproducible goes through these functions instead.
// Every random draw in the project takes an explicit Rng; there is no global generator.
// The full state (engine and the cached normal) can be saved and restored for checkpoints.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace brhpo {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) : engine_(seed) {}

  // Raw 64 random bits.
  uint64_t NextU64() { return engine_(); }
  // Uniform on [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer on [0, n) without modulo bias; n must be > 0.
  uint64_t UniformInt(uint64_t n);
  // Standard normal (Box-Muller, polar form); caches the second value of each pair.
  double Normal();
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // A new independent seed drawn from this generator (for child generators).
  uint64_t Split() { return engine_(); }

  // Full state as text, and back. Restore throws brhpo::Error on malformed text.
  std::string SaveState() const;
  void RestoreState(const std::string& state);

  bool operator==(const Rng& other) const;

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace brhpo

// The LibTorch comparator of `brhpo bench sac` (compiled only where CMake finds Torch):
// the same SAC update as agent/sac (twin critics, targets, tanh-Gaussian policy, Adam, Polyak
// every second step) written with LibTorch autograd, timed in this process.
#pragma once

namespace brhpo::bench {

struct LibTorchSacResult {
  double updates_per_s = 0;  // best over the repetitions
  double worst_updates_per_s = 0;
  double updates_per_cpu_s = 0;  // best over the repetitions, per CPU-second of the process
  int threads = 1;               // torch intra-op threads used
};

// Runs `reps` timed repetitions of about `seconds` each at the given sizes, with `threads`
// intra-op threads, after a short warm-up.
LibTorchSacResult RunLibTorchSac(int obs_dim, int goal_dim, int action_dim, int hidden, int batch,
                                 double seconds, int reps, int threads);

}  // namespace brhpo::bench
